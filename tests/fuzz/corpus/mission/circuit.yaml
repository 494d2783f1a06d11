# Circuit: a whole lap of four left corners (~165 m, 30+ s of flight); the goal is 7 m from
# the start, behind rock.
name: circuit
world: ../worlds/circuit.yaml
airframe: ../airframes/edge540.yaml
start: {position: [9, 4.0, 1.5], yaw: 0, speed: 6.0}
goal: {position: [4.0, 9.0, 1.5], tolerance_m: 0.5}
initial_perturbation: {position_m: 0.2, orientation_rad: 0.1}   # thesis §6.6.5
time_limit_s: 60
sensor: lidar
map: known
estimator: truth
dds: {enabled: true, domain: 0, interface: lo}
