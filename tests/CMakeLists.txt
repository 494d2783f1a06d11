# One test binary per source file (tests/<module>/<stem>.cpp -> <module>_<stem>), so modules
# developed side by side never block each other and no shared list needs editing.
function(aerobat_add_test_dir module)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${module}/*.cpp)
  foreach(src ${srcs})
    get_filename_component(stem ${src} NAME_WE)
    aerobat_add_gtest(${module}_${stem} SOURCES ${src} LIBS ${ARG_LIBS})
  endforeach()
endfunction()

aerobat_add_test_dir(core LIBS aerobat::core)
aerobat_add_test_dir(middleware LIBS aerobat::middleware)
aerobat_add_test_dir(sim LIBS aerobat::sim Ceres::ceres aerobat_opencv)
aerobat_add_test_dir(estimation LIBS aerobat::estimation aerobat::sim)
aerobat_add_test_dir(mapping LIBS aerobat::mapping aerobat::sim aerobat_opencv aerobat_octomap)
aerobat_add_test_dir(planning LIBS aerobat::planning aerobat::sim Ceres::ceres aerobat_ompl)
aerobat_add_test_dir(control LIBS aerobat::control aerobat::sim Ceres::ceres)
# DDS wrapper and loopback exchange (TopicMeter, the monitor's accounting, lives in aerobat::app).
aerobat_add_test_dir(dds LIBS aerobat::dds aerobat::app)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()

if(AEROBAT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
