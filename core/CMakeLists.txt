aerobat_add_module(core
  SOURCES
    src/config.cpp
    src/fault_spec.cpp
    src/pose_extrapolation.cpp
    src/random.cpp
    src/stats.cpp
    src/trajectory.cpp
  PUBLIC_DEPS Eigen3::Eigen ${AEROBAT_YAML_TARGET})
