// McapWriter throughput: 100k small JSON messages (about a state sample each) over 4 channels to
// a file in the temp directory, closed at the end. bytes_per_second counts message payload bytes;
// the file-size counter gives the compression achieved.
//
//   build/release/tests/mcap/bench_mcap_writer
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "aerobat/mcap/mcap_writer.hpp"

namespace {

using aerobat::mcap::Compression;

constexpr int kMessages = 100'000;

std::vector<std::string> makePayloads() {
  std::vector<std::string> out;
  out.reserve(kMessages);
  for (int i = 0; i < kMessages; ++i) {
    out.push_back(R"({"timestamp":{"sec":)" + std::to_string(i / 200) + R"(,"nsec":)" +
                  std::to_string((i % 200) * 5'000'000) + R"(},"frame_id":"world","pose":{"position":{"x":)" +
                  std::to_string(0.01 * i) + R"(,"y":)" + std::to_string(-0.003 * i) +
                  R"(,"z":1.5},"orientation":{"x":0,"y":0,"z":0.38,"w":0.92}}})");
  }
  return out;
}

void writeMessages(benchmark::State& state, Compression compression, int zstd_level) {
  static const std::vector<std::string> payloads = makePayloads();
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("aerobat_bench_" + std::to_string(::getpid()) + ".mcap");
  std::size_t payload_bytes = 0;
  for (const auto& p : payloads) payload_bytes += p.size();
  std::uint64_t file_bytes = 0;
  for (auto _ : state) {
    aerobat::mcap::McapWriterOptions options;
    options.compression = compression;
    options.zstd_level = zstd_level;
    aerobat::mcap::McapWriter writer(path, options);
    const std::uint16_t schema =
        writer.addSchema("foxglove.PoseInFrame", "jsonschema", R"({"type":"object"})");
    std::uint16_t channels[4];
    for (int c = 0; c < 4; ++c) channels[c] = writer.addChannel("/c" + std::to_string(c), "json", schema);
    for (int i = 0; i < kMessages; ++i) {
      const auto t = static_cast<std::uint64_t>(i) * 5'000'000u;
      if (writer.write(channels[i % 4], static_cast<std::uint32_t>(i), t, t,
                       payloads[static_cast<std::size_t>(i)]) != aerobat::mcap::WriteStatus::kOk) {
        state.SkipWithError("write failed");
        return;
      }
    }
    if (writer.close() != aerobat::mcap::WriteStatus::kOk) state.SkipWithError("close failed");
    file_bytes = writer.bytesWritten();
  }
  std::filesystem::remove(path);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * payload_bytes));
  state.SetItemsProcessed(state.iterations() * kMessages);
  state.counters["payload_MB"] = static_cast<double>(payload_bytes) / 1e6;
  state.counters["file_MB"] = static_cast<double>(file_bytes) / 1e6;
}

void BM_McapWrite100kZstd3(benchmark::State& s) {
  writeMessages(s, Compression::kZstd, 3);
}
void BM_McapWrite100kZstd1(benchmark::State& s) {
  writeMessages(s, Compression::kZstd, 1);
}
void BM_McapWrite100kLz4(benchmark::State& s) {
  writeMessages(s, Compression::kLz4, 0);
}
void BM_McapWrite100kNone(benchmark::State& s) {
  writeMessages(s, Compression::kNone, 0);
}
BENCHMARK(BM_McapWrite100kZstd3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_McapWrite100kZstd1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_McapWrite100kLz4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_McapWrite100kNone)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
