# The default mission of `aerobat run` / `make run`: the most complete configuration that
# works at this point (DESIGN.md §5), and the sustained real-time run (docs/realtime.md). A lap
# of the circuit (four left corners, ~165 m), navigated by stereo vision alone: the S-UKF-LG
# stereo-inertial estimate, an OctoMap built from the stereo camera on that estimate, and the
# frontier horizon with map prediction. The lap is flown in a map it has never seen. Success
# rate: docs/results.md, the default mission. The thesis' own mission is hallway.yaml.
name: default
world: ../worlds/circuit.yaml
airframe: ../airframes/edge540.yaml
start: {position: [9, 4.0, 1.5], yaw: 0, speed: 6.0}
goal: {position: [4.0, 9.0, 1.5], tolerance_m: 0.5}
initial_perturbation: {position_m: 0.2, orientation_rad: 0.1}   # thesis §6.6.5
time_limit_s: 60
sensor: stereo
map: observed
estimator: ukf
planner: {horizon: frontier_prediction}
dds: {enabled: true, domain: 0, interface: lo}
#--set
faults=camera_blackout:at=8:for=1;frame_delay:at=9:for=1:ms=150
