file(GLOB AEROBAT_MAPPING_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# Ceres is PUBLIC: distance_field.hpp exposes ceres::BiCubicInterpolator (header-only use) so
# the field can be evaluated with ceres::Jet by the transcription. aerobat::sim is PUBLIC:
# map_predictor.hpp simulates the sensors against the true world (thesis §6.4.2).
aerobat_add_module(mapping
  SOURCES ${AEROBAT_MAPPING_SRCS}
  PUBLIC_DEPS aerobat::core aerobat::sim Ceres::ceres
  PRIVATE_DEPS aerobat_opencv aerobat_octomap aerobat_pcl)
