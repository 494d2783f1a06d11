# One Google Benchmark binary per tests/bench/bench_*.cpp; run them all with `make bench`.
find_package(Boost REQUIRED)
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(${stem} ${src})
  target_include_directories(${stem} SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
  target_link_libraries(${stem} PRIVATE aerobat_flags aerobat::core aerobat::middleware aerobat::sim
    aerobat::estimation aerobat::mapping aerobat::planning aerobat::control
    Ceres::ceres aerobat_opencv aerobat_octomap aerobat_pcl aerobat_ompl
    benchmark::benchmark Threads::Threads)
endforeach()
# The map prediction's true world is the app's adapter over the simulator.
if(TARGET bench_mapping)
  target_link_libraries(bench_mapping PRIVATE aerobat::app)
endif()
# The transcription backends replay recorded problems (apps' problem log and mission loader).
if(TARGET bench_nmpc)
  target_link_libraries(bench_nmpc PRIVATE aerobat::app)
endif()
# The latency-chain benchmark flies the whole stack in-process.
if(TARGET bench_latency_chain)
  target_link_libraries(bench_latency_chain PRIVATE aerobat::app)
  target_compile_definitions(bench_latency_chain PRIVATE AEROBAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
