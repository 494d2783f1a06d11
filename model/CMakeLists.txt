file(GLOB AEROBAT_MODEL_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The vehicle model every module shares (DESIGN.md §1): airframe, flat-plate dynamics, trim,
# integrator, linearisation, camera rig geometry. Depends on core only; Ceres is private (the
# trim solver and the autodiff linearisation use it inside .cpp files; the dynamics header is
# a template its users instantiate with ceres::Jet themselves).
aerobat_add_module(model
  SOURCES ${AEROBAT_MODEL_SRCS}
  PUBLIC_DEPS aerobat::core
  PRIVATE_DEPS Ceres::ceres)
