# apps/: the only place that knows every module. Everything but main() lives in aerobat_app so
# tests can drive the commands in-process.
file(GLOB AEROBAT_APP_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM AEROBAT_APP_SRCS ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
aerobat_add_module(app
  SOURCES ${AEROBAT_APP_SRCS}
  PUBLIC_DEPS aerobat::core aerobat::middleware aerobat::dds aerobat::sim aerobat::estimation aerobat::mapping
              aerobat::planning aerobat::control
  PRIVATE_DEPS aerobat_opencv aerobat_octomap)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
  add_executable(aerobat src/main.cpp)
  target_link_libraries(aerobat PRIVATE aerobat_flags aerobat::app)
endif()
