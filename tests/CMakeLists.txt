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

# Test binaries that run a real-time executor, a whole flight or many busy threads: they hold
# the realtime_cpu lock (see aerobat_add_gtest), so that no two of them share the 2 cores.
set(AEROBAT_REALTIME_CPU_TESTS
  middleware_realtime_executor_test     # RealtimeExecutor.ReportsExactlyTheInjectedDeadlineMisses, ...
  middleware_mailbox_stress_test
  middleware_spsc_queue_stress_test
  dds_dds_bridge_test                   # flights without DDS
  integration_dds_monitor_test          # DdsMonitor.SeesEveryTopicAtItsNominalRateFromARealtimeRun, ...
  integration_nmpc_flight_test          # a real-time and a lockstep hallway flight
  integration_estimation_flight_test    # UKF flights, one on the real-time executor
  integration_mapping_flight_test
  integration_run_command_test
  integration_campaign_command_test     # campaigns of two runs at a time
  integration_flight_recorder_test      # real-time runs killed and signalled
  integration_fault_flight_test         # lockstep flights with faults, a campaign of two runs
  worlds_generated_flight_test)         # a lockstep flight of a generated world

aerobat_add_test_dir(core LIBS aerobat::core)
aerobat_add_test_dir(middleware LIBS aerobat::middleware)
aerobat_add_test_dir(model LIBS aerobat::model Ceres::ceres)
aerobat_add_test_dir(sim LIBS aerobat::sim aerobat_opencv)
aerobat_add_test_dir(estimation LIBS aerobat::estimation aerobat::sim)
aerobat_add_test_dir(mapping LIBS aerobat::mapping aerobat::sim aerobat_opencv aerobat_octomap)
# The map predictor's true world in its test is the app's adapter over the simulator.
target_link_libraries(mapping_map_predictor_test PRIVATE aerobat::app)
aerobat_add_test_dir(planning LIBS aerobat::planning Ceres::ceres aerobat_ompl)
# The Ipopt backend replays recorded problems (apps' problem log and mission loader).
target_link_libraries(planning_ipopt_transcription_test PRIVATE aerobat::app)
aerobat_add_test_dir(control LIBS aerobat::control aerobat::model Ceres::ceres)
# The world generator; its tests load the missions it writes (apps' mission loader, run command).
aerobat_add_test_dir(worlds LIBS aerobat::worlds aerobat::sim aerobat::app)
# DDS wrapper and loopback exchange (TopicMeter, the monitor's accounting, lives in aerobat::app).
aerobat_add_test_dir(dds LIBS aerobat::dds aerobat::app)
# The layering of DESIGN.md §1 (link graph and includes).
add_subdirectory(architecture)
# MCAP writer: unit tests and the independent Node reader (tests/mcap/CMakeLists.txt).
add_subdirectory(mcap)
# The live view (`aerobat foxglove`): unit tests and the independent Node client (tests/foxglove/).
add_subdirectory(foxglove)
# Fuzz targets, replayed over their corpus and regression inputs (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()
# `aerobat campaign --backend slurm` on a one-node Slurm cluster started for the test.
add_subdirectory(cluster)

if(AEROBAT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
