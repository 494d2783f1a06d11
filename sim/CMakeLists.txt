file(GLOB AEROBAT_SIM_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
aerobat_add_module(sim
  SOURCES ${AEROBAT_SIM_SRCS}
  PUBLIC_DEPS aerobat::core aerobat::model)
