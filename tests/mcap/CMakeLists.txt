# aerobat::mcap tests: one GoogleTest binary per tests/mcap/*.cpp (the structural reader in
# mcap_test_reader.hpp decompresses with zstd/lz4 itself), and the independent reader: the
# fixture writer below read back by @mcap/core in Node (node/run_node_reader.sh; SKIP without node).
aerobat_add_test_dir(mcap LIBS aerobat::mcap aerobat_zstd PkgConfig::AEROBAT_LZ4 ZLIB::ZLIB)

add_executable(write_mcap_fixture ${CMAKE_CURRENT_SOURCE_DIR}/node/write_mcap_fixture.cpp)
target_link_libraries(write_mcap_fixture PRIVATE aerobat_flags aerobat::mcap)
add_test(NAME McapNodeReader.ReadsTheWriterOutput
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/node/run_node_reader.sh
                 $<TARGET_FILE:write_mcap_fixture> ${CMAKE_BINARY_DIR}/node/mcap)
set_tests_properties(McapNodeReader.ReadsTheWriterOutput PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# A run's flight.mcap (McapSink) read back by the same independent reader, its messages
# counted against the run's CSV/JSONL files; a real-time run killed with SIGKILL keeps the
# chunks written so far readable.
if(TARGET aerobat)
  add_test(NAME McapNodeReader.AccountsForEveryMessageOfAFlight
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/node/run_flight_check.sh $<TARGET_FILE:aerobat>
                   ${CMAKE_BINARY_DIR}/node/mcap ${PROJECT_SOURCE_DIR})
  set_tests_properties(McapNodeReader.AccountsForEveryMessageOfAFlight PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK realtime_cpu)
endif()

if(AEROBAT_BUILD_BENCH)
  add_executable(bench_mcap_writer ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_mcap_writer.cpp)
  target_link_libraries(bench_mcap_writer PRIVATE aerobat_flags aerobat::mcap benchmark::benchmark)
endif()
