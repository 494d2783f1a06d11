file(GLOB AEROBAT_ESTIMATION_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# OpenCV is used by the image front end only, inside .cpp files (never in public headers).
aerobat_add_module(estimation
  SOURCES ${AEROBAT_ESTIMATION_SRCS}
  PUBLIC_DEPS aerobat::core aerobat::model
  PRIVATE_DEPS aerobat_opencv)
