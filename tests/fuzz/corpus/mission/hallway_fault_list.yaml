# The thesis' hallway mission (§5.2.2): start mid-straight, goal around two corners.
name: hallway
world: ../worlds/hallway.yaml
airframe: ../airframes/edge540.yaml
start: {position: [8, 9.6, 1.5], yaw: 0, speed: 6.0}
goal: {position: [47, 28.4, 1.5], tolerance_m: 0.5}
initial_perturbation: {position_m: 0.2, orientation_rad: 0.1}   # thesis §6.6.5
time_limit_s: 40
sensor: lidar
map: known
estimator: truth
dds: {enabled: true, domain: 0, interface: lo}
#--set
faults=[planner_infeasible:at=4:cycles=5, lidar_dropout:at=2:for=1, imu_bias_step:at=1:accel=0.3:gyro=0.03]
