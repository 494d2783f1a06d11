file(GLOB AEROBAT_MAPPING_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
aerobat_add_module(mapping
  SOURCES ${AEROBAT_MAPPING_SRCS}
  PUBLIC_DEPS aerobat::core
  PRIVATE_DEPS aerobat_opencv aerobat_octomap aerobat_pcl)
