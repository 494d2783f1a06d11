# aerobat::mcap — an MCAP (https://mcap.dev/spec) file writer: chunked, zstd/lz4-compressed, with
# message indexes, a summary section and summary offsets, written from the specification.
# The flight recorder's writer thread owns one per run (flight.mcap, issues #13/#14).
# zstd, lz4 and zlib (CRC-32) stay private: the public headers name none of them.
aerobat_add_module(mcap
  SOURCES
    src/chunk_compressor.cpp
    src/compression.cpp
    src/file_output.cpp
    src/mcap_records.cpp
    src/mcap_writer.cpp
  PRIVATE_DEPS aerobat_zstd PkgConfig::AEROBAT_LZ4 ZLIB::ZLIB)
