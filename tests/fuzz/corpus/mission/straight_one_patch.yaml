# Thesis §5.4 simplified case, feature-poor: a straight hallway, goal straight ahead, walls,
# floor and ceiling blank except one textured patch group on the left wall at the landmark
# group (worlds/straight_one_patch.yaml); camera at 100 Hz as in the thesis. The estimator is
# the stereo S-UKF-LG, the one consumer of the images.
name: straight_one_patch
world: ../worlds/straight_one_patch.yaml
airframe: ../airframes/edge540.yaml
start: {position: [4, 2.6, 1.5], yaw: 0, speed: 6.0}
goal: {position: [36, 2.6, 1.5], tolerance_m: 0.5}
initial_perturbation: {position_m: 0.2, orientation_rad: 0.1}   # thesis §6.6.5
time_limit_s: 40
sensor: lidar
map: known
estimator: ukf
sensors: {camera: {rate_hz: 100}}
dds: {enabled: true, domain: 0, interface: lo}
