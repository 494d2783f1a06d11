# U-turn: two right corners back along a thick wall.
name: u_turn
world: ../worlds/u_turn.yaml
airframe: ../airframes/edge540.yaml
start: {position: [6, 10.75, 1.5], yaw: 0, speed: 6.0}
goal: {position: [8, 3.75, 1.5], tolerance_m: 0.5}
initial_perturbation: {position_m: 0.2, orientation_rad: 0.1}   # thesis §6.6.5
time_limit_s: 40
sensor: lidar
map: known
estimator: truth
dds: {enabled: true, domain: 0, interface: lo}
