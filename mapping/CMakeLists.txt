file(GLOB AEROBAT_MAPPING_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# Ceres is PUBLIC: distance_field.hpp exposes ceres::BiCubicInterpolator (header-only use) so
# the field can be evaluated with ceres::Jet by the transcription. aerobat::model is PUBLIC:
# map_predictor.hpp takes the camera geometry. The true world of the perfect map prediction
# (thesis §6.4.2) comes in through mapping::TrueWorldView, implemented by the app.
aerobat_add_module(mapping
  SOURCES ${AEROBAT_MAPPING_SRCS}
  PUBLIC_DEPS aerobat::core aerobat::model Ceres::ceres
  PRIVATE_DEPS aerobat_opencv aerobat_octomap aerobat_pcl)
