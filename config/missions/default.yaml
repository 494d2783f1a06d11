# The default mission of `aerobat run` / `make run`: the most complete configuration that
# works at this point (DESIGN.md §5). Today: the thesis hallway in a known map, flown on the
# stack's own S-UKF-LG stereo-inertial estimate (20/20 lockstep seeds; README, estimation). It
# moves to an observed stereo map with a frontier horizon once those reach their targets.
name: default
world: ../worlds/hallway.yaml
airframe: ../airframes/edge540.yaml
start: {position: [8, 9.6, 1.5], yaw: 0, speed: 6.0}
goal: {position: [47, 28.4, 1.5], tolerance_m: 0.5}
initial_perturbation: {position_m: 0.2, orientation_rad: 0.1}
time_limit_s: 40
sensor: lidar
map: known
estimator: ukf
dds: {enabled: true, domain: 0, interface: lo}
