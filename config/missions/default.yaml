# The default mission of `aerobat run` / `make run`: the most complete configuration that
# works at this point (DESIGN.md §5). Today: the thesis hallway in a known map with the true
# state. It moves to stereo + S-UKF-LG + observed map + frontier horizon as those land.
name: default
world: ../worlds/hallway.yaml
airframe: ../airframes/edge540.yaml
start: {position: [8, 9.6, 1.5], yaw: 0, speed: 6.0}
goal: {position: [47, 28.4, 1.5], tolerance_m: 0.5}
initial_perturbation: {position_m: 0.2, orientation_rad: 0.1}
time_limit_s: 40
sensor: lidar
map: known
estimator: truth
dds: {enabled: true, domain: 0, interface: lo}
