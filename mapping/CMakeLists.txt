file(GLOB AEROBAT_MAPPING_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# Ceres is PUBLIC: distance_field.hpp exposes ceres::BiCubicInterpolator (header-only use) so
# the field can be evaluated with ceres::Jet by the transcription.
aerobat_add_module(mapping
  SOURCES ${AEROBAT_MAPPING_SRCS}
  PUBLIC_DEPS aerobat::core Ceres::ceres
  PRIVATE_DEPS aerobat_opencv aerobat_octomap aerobat_pcl)
