# The live view (`aerobat foxglove`): GoogleTest binaries per tests/foxglove/*.cpp (the protocol's
# framing, the bridge from DDS samples to channel messages, the server with a Beast client), and
# the independent client: @foxglove/ws-protocol in Node subscribing to every channel while a
# short lockstep flight publishes on DDS domain 232, which no other test uses
# (node/run_foxglove_client.sh; SKIP without node).
aerobat_add_test_dir(foxglove LIBS aerobat::app)
# The Beast client's Asio uses std::atomic_thread_fence, which -Wtsan reports (apps/CMakeLists.txt).
if(AEROBAT_SANITIZER STREQUAL "tsan")
  set_source_files_properties(foxglove_server_test.cpp PROPERTIES COMPILE_OPTIONS "-Wno-tsan")
elseif(AEROBAT_SANITIZER STREQUAL "asan" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 with ASan's instrumentation reports boost::optional in Beast's response parser
  # (the client's side, basic_parser.hpp) as maybe-uninitialized: a false positive in the
  # library's inlined code that stopped `make asan` here.
  set_source_files_properties(foxglove_server_test.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
endif()

add_test(NAME FoxgloveNodeClient.SeesTheFlightLive
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/node/run_foxglove_client.sh
                 $<TARGET_FILE:aerobat> ${PROJECT_SOURCE_DIR}/config/missions/default.yaml 232
                 ${CMAKE_BINARY_DIR}/node/foxglove)
# A flight in lockstep beside the bridge: one at a time with the other whole-flight tests.
set_tests_properties(FoxgloveNodeClient.SeesTheFlightLive PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                     LABELS "foxglove;node" RESOURCE_LOCK realtime_cpu)
