// write_mcap_fixture: writes an MCAP file with aerobat::mcap for the independent Node reader
// (read_mcap.mjs). Four channels, JSON messages; three carry jsonschema schemas shaped like
// Foxglove's well-known ones, one has no schema. Message i of a channel has "seq": i; log times
// are strictly increasing across the file (1 ms apart) so that chunks hold disjoint time ranges.
//
//   write_mcap_fixture --out FILE --compression zstd|lz4|none --chunk-size BYTES --counts P,L,S,R
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "aerobat/mcap/mcap_writer.hpp"

namespace {

using aerobat::mcap::McapWriter;
using aerobat::mcap::WriteStatus;

constexpr std::string_view kPoseSchema = R"({
  "title": "foxglove.PoseInFrame", "type": "object",
  "properties": {
    "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}},
                  "required": ["sec", "nsec"]},
    "frame_id": {"type": "string"},
    "pose": {"type": "object", "required": ["position", "orientation"], "properties": {
      "position": {"type": "object", "required": ["x", "y", "z"], "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}},
      "orientation": {"type": "object", "required": ["x", "y", "z", "w"], "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}}}},
    "seq": {"type": "integer"}
  },
  "required": ["timestamp", "frame_id", "pose", "seq"]
})";

constexpr std::string_view kLogSchema = R"({
  "title": "foxglove.Log", "type": "object",
  "properties": {
    "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}},
                  "required": ["sec", "nsec"]},
    "level": {"type": "integer"}, "message": {"type": "string"}, "name": {"type": "string"},
    "file": {"type": "string"}, "line": {"type": "integer"}, "seq": {"type": "integer"}
  },
  "required": ["timestamp", "level", "message", "name", "file", "line", "seq"]
})";

constexpr std::string_view kStatsSchema = R"({
  "title": "aerobat.TaskStats", "type": "object",
  "properties": {"task": {"type": "string"}, "exec_ms": {"type": "number"}, "misses": {"type": "integer"},
                 "seq": {"type": "integer"}},
  "required": ["task", "exec_ms", "misses", "seq"]
})";

std::string stamp(std::uint64_t t_ns) {
  return R"({"sec":)" + std::to_string(t_ns / 1'000'000'000) + R"(,"nsec":)" +
         std::to_string(t_ns % 1'000'000'000) + "}";
}

std::string message(int channel, std::uint32_t seq, std::uint64_t t_ns) {
  const std::string s = std::to_string(seq);
  switch (channel) {
    case 0:
      return R"({"timestamp":)" + stamp(t_ns) + R"(,"frame_id":"world","pose":{"position":{"x":)" + s +
             R"(,"y":-2.5,"z":1.5},"orientation":{"x":0,"y":0,"z":0.3826834,"w":0.9238795}},"seq":)" + s +
             "}";
    case 1:
      return R"({"timestamp":)" + stamp(t_ns) + R"(,"level":2,"message":"event )" + s +
             R"(","name":"aerobat","file":"","line":0,"seq":)" + s + "}";
    case 2:
      return R"({"task":"control","exec_ms":0.)" + std::to_string(100 + seq % 900) + R"(,"misses":0,"seq":)" +
             s + "}";
    default:
      return R"({"seq":)" + s + "}";
  }
}

struct Args {
  std::string out;
  aerobat::mcap::McapWriterOptions options;
  std::vector<std::uint32_t> counts;
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "write_mcap_fixture: %s\nusage: write_mcap_fixture --out FILE "
               "--compression zstd|lz4|none --chunk-size BYTES --counts P,L,S,R\n",
               why.c_str());
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string_view key = argv[i];
    const std::string value = argv[i + 1];
    if (key == "--out") {
      a.out = value;
    } else if (key == "--compression") {
      const auto c = aerobat::mcap::parseCompression(value);
      if (!c) usage("unknown compression " + value);
      a.options.compression = *c;
    } else if (key == "--chunk-size") {
      a.options.chunk_size_bytes = std::stoul(value);
    } else if (key == "--counts") {
      for (std::size_t at = 0; at <= value.size();) {
        const std::size_t comma = std::min(value.find(',', at), value.size());
        a.counts.push_back(static_cast<std::uint32_t>(std::stoul(value.substr(at, comma - at))));
        at = comma + 1;
      }
    } else {
      usage("unknown option " + std::string(key));
    }
  }
  if (a.out.empty() || a.counts.size() != 4) usage("--out and four --counts are required");
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  McapWriter writer(args.out, args.options);
  const std::uint16_t pose = writer.addSchema("foxglove.PoseInFrame", "jsonschema", kPoseSchema);
  const std::uint16_t log = writer.addSchema("foxglove.Log", "jsonschema", kLogSchema);
  const std::uint16_t stats = writer.addSchema("aerobat.TaskStats", "jsonschema", kStatsSchema);
  const std::vector<std::uint16_t> channels = {
      writer.addChannel("/aerobat/pose", "json", pose, {{"frame_id", "world"}}),
      writer.addChannel("/aerobat/events", "json", log),
      writer.addChannel("/aerobat/stats/control", "json", stats),
      writer.addChannel("/aerobat/raw", "json", 0),
  };
  if (writer.addMetadata("fixture", {{"writer", "write_mcap_fixture"}}) != WriteStatus::kOk) return 1;
  // Spread each channel's messages evenly over the file: message i of a channel with n messages
  // sits at (i + 0.5) / n; ties keep channel order.
  std::vector<std::tuple<double, int, std::uint32_t>> order;
  for (int c = 0; c < 4; ++c) {
    const auto n = args.counts[static_cast<std::size_t>(c)];
    for (std::uint32_t i = 0; i < n; ++i) order.emplace_back((i + 0.5) / n, c, i);
  }
  std::sort(order.begin(), order.end());
  std::uint64_t t_ns = 1'700'000'000'000'000'000ull;
  for (const auto& [when, c, seq] : order) {
    (void)when;
    t_ns += 1'000'000;
    const std::string data = message(c, seq, t_ns);
    if (writer.write(channels[static_cast<std::size_t>(c)], seq, t_ns, t_ns - 1000, data) !=
        WriteStatus::kOk) {
      std::fprintf(stderr, "write_mcap_fixture: write failed: %s\n", writer.error().c_str());
      return 1;
    }
  }
  if (writer.close() != WriteStatus::kOk) {
    std::fprintf(stderr, "write_mcap_fixture: close failed: %s\n", writer.error().c_str());
    return 1;
  }
  std::printf("wrote %s: %llu messages in %zu chunks, %llu bytes\n", args.out.c_str(),
              static_cast<unsigned long long>(writer.messageCount()), writer.chunkCount(),
              static_cast<unsigned long long>(writer.bytesWritten()));
  return 0;
}
