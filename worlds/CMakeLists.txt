# worlds/: the procedural world generator (issue #19): corridors, turns, rooms with pillars,
# dead ends, T-junctions and loops, written as map_server worlds with a mission each.
file(GLOB AEROBAT_WORLDS_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
aerobat_add_module(worlds
  SOURCES ${AEROBAT_WORLDS_SRCS}
  PUBLIC_DEPS aerobat::core aerobat::model aerobat::sim
  PRIVATE_DEPS aerobat_opencv)
