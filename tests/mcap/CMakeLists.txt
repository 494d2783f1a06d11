# aerobat::mcap tests: one GoogleTest binary per tests/mcap/*.cpp (the structural reader in
# mcap_test_reader.hpp decompresses with zstd/lz4 itself).
aerobat_add_test_dir(mcap LIBS aerobat::mcap aerobat_zstd PkgConfig::AEROBAT_LZ4 ZLIB::ZLIB)

if(AEROBAT_BUILD_BENCH)
  add_executable(bench_mcap_writer ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_mcap_writer.cpp)
  target_link_libraries(bench_mcap_writer PRIVATE aerobat_flags aerobat::mcap benchmark::benchmark)
endif()
