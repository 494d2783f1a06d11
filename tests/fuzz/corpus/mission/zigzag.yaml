# Zigzag: left, right, left in 3.0 m corridors.
name: zigzag
world: ../worlds/zigzag.yaml
airframe: ../airframes/edge540.yaml
start: {position: [5, 3.5, 1.5], yaw: 0, speed: 6.0}
goal: {position: [33.5, 27, 1.5], tolerance_m: 0.5}
initial_perturbation: {position_m: 0.2, orientation_rad: 0.1}   # thesis §6.6.5
time_limit_s: 40
sensor: lidar
map: known
estimator: truth
dds: {enabled: true, domain: 0, interface: lo}
