# `aerobat campaign --backend slurm` against a real Slurm: slurm_cluster.sh starts a one-node
# cluster (root only; ctest SKIP otherwise), runs the GoogleTest binary below in it and stops
# every process it started. Two ctest entries, one cluster each: real flights (the
# realtime_cpu lock, as every heavy test) and stand-in runs that hang until the cluster kills,
# cancels or interrupts them (no CPU; minutes of waiting for Slurm's one-minute time limit).
if(NOT TARGET aerobat)
  return()
endif()
add_executable(cluster_slurm_campaign_test ${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign_test.cpp)
target_link_libraries(cluster_slurm_campaign_test PRIVATE aerobat_flags aerobat::app GTest::gtest GTest::gtest_main
                      Threads::Threads)
target_include_directories(cluster_slurm_campaign_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(cluster_slurm_campaign_test PRIVATE AEROBAT_EXE="$<TARGET_FILE:aerobat>")
add_dependencies(cluster_slurm_campaign_test aerobat)

foreach(suite Flights Faults)
  add_test(NAME SlurmCampaign${suite}.OnAOneNodeCluster
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster.sh $<TARGET_FILE:cluster_slurm_campaign_test>
                   --gtest_filter=SlurmCampaign${suite}.*)
  set_tests_properties(SlurmCampaign${suite}.OnAOneNodeCluster PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1200
                       ENVIRONMENT "AEROBAT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
# Two clusters at once would share the node's name: one at a time.
set_tests_properties(SlurmCampaignFlights.OnAOneNodeCluster PROPERTIES RESOURCE_LOCK "realtime_cpu;slurm_cluster")
set_tests_properties(SlurmCampaignFaults.OnAOneNodeCluster PROPERTIES RESOURCE_LOCK slurm_cluster)
