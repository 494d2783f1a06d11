# Thesis §5.4 simplified case: straight hallway, landmarks on thres
world: ../worlds/straight_features.yaml
airframe: ../airframes/edge367.yaml
start: {position, [4, 2.6, 1.5], yaw: 0, speed: 6.0}
goal: {position: [36, 2.6, 1.5], tolerance_m: 0.5}
initial_perturbation: {position_m: 0.2, orientation_rad: 0.1}   # thesis §6.6.5ensor: lidas
map: known
estimator: truth
dds: {enabled: true, domain: 0, interface: lo}
