file(GLOB AEROBAT_PLANNING_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
aerobat_add_module(planning
  SOURCES ${AEROBAT_PLANNING_SRCS}
  PUBLIC_DEPS aerobat::core aerobat::model aerobat::mapping aerobat::control
  PRIVATE_DEPS Ceres::ceres aerobat_ompl PkgConfig::AEROBAT_IPOPT)
