# Fuzz targets (README, Fuzzing): one per input aerobat takes from a user or the network. Each
# <target>_fuzz.cpp defines LLVMFuzzerTestOneInput and is built
#  - under the `fuzz` preset (clang, AEROBAT_SANITIZER=fuzzer) as the libFuzzer binary
#    <target>_fuzz, which `make fuzz` runs (tests/fuzz/run_fuzzers.sh);
#  - under every other preset into the test <target>_fuzz_replay (replay_test.cpp), which feeds
#    it every file of corpus/<target>/ and regressions/<target>/, so `make test` replays them.
set(AEROBAT_FUZZ_TARGETS cli mission world dds_sample)
set(AEROBAT_FUZZ_LIBS_cli aerobat::app)
set(AEROBAT_FUZZ_LIBS_mission aerobat::app)
set(AEROBAT_FUZZ_LIBS_world aerobat::sim)
set(AEROBAT_FUZZ_LIBS_dds_sample aerobat::app aerobat::dds)
# The suite name of each replay test (ctest names must differ between binaries).
set(AEROBAT_FUZZ_SUITE_cli CliFuzzReplay)
set(AEROBAT_FUZZ_SUITE_mission MissionFuzzReplay)
set(AEROBAT_FUZZ_SUITE_world WorldFuzzReplay)
set(AEROBAT_FUZZ_SUITE_dds_sample DdsSampleFuzzReplay)

foreach(t ${AEROBAT_FUZZ_TARGETS})
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${t}_fuzz.cpp)
  if(AEROBAT_SANITIZER STREQUAL "fuzzer")
    set(bin ${t}_fuzz)
    add_executable(${bin} ${src})
    target_link_options(${bin} PRIVATE -fsanitize=fuzzer)
  else()
    set(bin ${t}_fuzz_replay)
    aerobat_add_gtest(${bin} SOURCES ${src} ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.cpp)
    target_compile_definitions(${bin} PRIVATE AEROBAT_FUZZ_TARGET="${t}" AEROBAT_FUZZ_SUITE=${AEROBAT_FUZZ_SUITE_${t}})
  endif()
  target_link_libraries(${bin} PRIVATE aerobat_flags ${AEROBAT_FUZZ_LIBS_${t}})
  target_include_directories(${bin} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${bin} PRIVATE AEROBAT_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

if(NOT AEROBAT_SANITIZER STREQUAL "fuzzer")
  # The DDS codec the dds_sample target decodes with, and the corpus it is seeded with.
  target_sources(dds_sample_fuzz_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/dds_sample_codec_test.cpp)
endif()
if(NOT AEROBAT_SANITIZER STREQUAL "fuzzer")
  add_executable(make_dds_sample_seeds EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/make_dds_sample_seeds.cpp)
  target_link_libraries(make_dds_sample_seeds PRIVATE aerobat_flags aerobat::dds)
  target_compile_definitions(make_dds_sample_seeds PRIVATE AEROBAT_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
