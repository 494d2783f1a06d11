# The thesis' hallway mission (§5.2.2) in a feature-poor hallway (§5.3's open question): walls,
# floor and ceiling blank except random textured patches on 10 % of the area
# (worlds/hallway_feature_poor.yaml). The estimator is the stereo S-UKF-LG, the one consumer of
# the images; `--set estimator=truth` flies the plain hallway mission here.
name: hallway_feature_poor
world: ../worlds/hallway_feature_poor.yaml
airframe: ../airframes/edge540.yaml
start: {position: [8, 9.6, 1.5], yaw: 0, speed: 6.0}
goal: {position: [47, 28.4, 1.5], tolerance_m: 0.5}
initial_perturbation: {position_m: 0.2, orientation_rad: 0.1}   # thesis §6.6.5
time_limit_s: 40
sensor: lidar
map: known
estimator: ukf
dds: {enabled: true, domain: 0, interface: lo}
#--set
world_texture.patch_fraction=0.2
