// Sensor simulation cost: stereo pair render (goal: far below the 33 ms camera period, aim
// < 5 ms), LIDAR scan (10 ms period), IMU sample, landmark camera, world queries.
// Worlds are found through AEROBAT_SOURCE_DIR, the current directory or the binary's path.
// AEROBAT_RENDER_DUMP=DIR also writes the hallway start view (left, right, disparity scaled
// 0..16 px to 0..255) as PGM.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "aerobat/core/random.hpp"
#include "aerobat/sim/imu_model.hpp"
#include "aerobat/sim/landmark_camera.hpp"
#include "aerobat/sim/lidar_model.hpp"
#include "aerobat/sim/pgm.hpp"
#include "aerobat/sim/stereo_camera.hpp"
#include "aerobat/sim/world.hpp"

namespace {

using namespace aerobat;

std::filesystem::path worldPath(const std::string& name) {
  const std::filesystem::path rel = std::filesystem::path("config") / "worlds" / (name + ".yaml");
  std::vector<std::filesystem::path> roots;
  if (const char* dir = std::getenv("AEROBAT_SOURCE_DIR")) roots.emplace_back(dir);
  roots.emplace_back(std::filesystem::current_path());
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  for (auto p = exe.parent_path(); !ec && !p.empty() && p != p.root_path(); p = p.parent_path()) roots.push_back(p);
  for (const auto& r : roots) {
    if (std::filesystem::exists(r / rel)) return r / rel;
  }
  return rel;
}

const sim::World& hallway() {
  static const sim::World w = sim::World::loadFile(worldPath("hallway"));
  return w;
}

struct Pose {
  Eigen::Vector3d p;
  double yaw;
};
const Pose kPoses[] = {{{8.0, 9.6, 1.5}, 0.0}, {{27.0, 9.6, 1.5}, 0.5}, {{31.6, 20.0, 1.2}, 2.3}};

void BM_StereoPair(benchmark::State& state) {
  const Pose& pose = kPoses[state.range(0)];
  const bool with_truth = state.range(1) != 0;
  sim::CameraOptions o;
  o.pixel_noise_sigma = 2.0;
  sim::StereoCamera cam(hallway(), o, 1);
  core::StereoFrame frame;
  sim::StereoTruth truth;
  for (auto _ : state) {
    cam.render(0, pose.p, pose.yaw, frame, with_truth ? &truth : nullptr);
    benchmark::DoNotOptimize(frame.left.pixels.data());
  }
  state.SetLabel(with_truth ? "320x240 pair + depth + disparity" : "320x240 pair");
}
BENCHMARK(BM_StereoPair)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);

void BM_StereoCameraConstruct(benchmark::State& state) {
  for (auto _ : state) {
    sim::StereoCamera cam(hallway(), sim::CameraOptions{}, 1);
    benchmark::DoNotOptimize(&cam);
  }
  state.SetLabel("textures + mips");
}
BENCHMARK(BM_StereoCameraConstruct)->Unit(benchmark::kMillisecond);

void BM_LidarScan(benchmark::State& state) {
  sim::LidarOptions o;
  o.range_noise_sigma = 0.01;
  sim::LidarModel lidar(hallway(), o, 1);
  core::LidarScan scan;
  int i = 0;
  for (auto _ : state) {
    const Pose& pose = kPoses[i++ % 3];
    lidar.scan(0, pose.p, pose.yaw, scan);
    benchmark::DoNotOptimize(scan.ranges.data());
  }
  state.SetLabel("100 beams, 10 m");
}
BENCHMARK(BM_LidarScan)->Unit(benchmark::kMicrosecond);

void BM_ImuSample(benchmark::State& state) {
  sim::ImuModel imu(sim::ImuOptions{}, 1);
  const Eigen::Vector3d f(0.1, 0.2, 9.81), w(0.01, 0.02, 0.03);
  for (auto _ : state) {
    core::ImuSample s = imu.measure(0, f, w);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_ImuSample);

void BM_LandmarkObserve(benchmark::State& state) {
  sim::LandmarkCamera cam(hallway(), sim::CameraOptions{}, 1);
  sim::LandmarkFrame f;
  int i = 0;
  for (auto _ : state) {
    const Pose& pose = kPoses[i++ % 3];
    cam.observe(0, pose.p, pose.yaw, f);
    benchmark::DoNotOptimize(f.count);
  }
  state.SetLabel(std::to_string(hallway().landmarks().size()) + " landmarks in the world");
}
BENCHMARK(BM_LandmarkObserve)->Unit(benchmark::kMicrosecond);

void BM_SignedDistance(benchmark::State& state) {
  const sim::World& w = hallway();
  core::Rng rng(1);
  std::vector<Eigen::Vector3d> pts;
  while (pts.size() < 4096) {
    const Eigen::Vector3d p(rng.uniform(0, 52), rng.uniform(0, 38), 1.5);
    if (!w.occupied(p.x(), p.y())) pts.push_back(p);
  }
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(w.signedDistance(pts[i++ & 4095]));
  state.SetLabel("random free points, exact");
}
BENCHMARK(BM_SignedDistance);

void BM_Raycast2D(benchmark::State& state) {
  const sim::World& w = hallway();
  core::Rng rng(2);
  double a = 0.0;
  for (auto _ : state) {
    a += 0.01;
    benchmark::DoNotOptimize(w.raycast2D({8.0, 9.6}, a, 10.0));
  }
  state.SetLabel("10 m max, from the start");
}
BENCHMARK(BM_Raycast2D);

void BM_WorldLoad(benchmark::State& state) {
  const auto path = worldPath("hallway");
  for (auto _ : state) {
    sim::World w = sim::World::loadFile(path);
    benchmark::DoNotOptimize(w.occupancy().data());
  }
  state.SetLabel("hallway YAML + 520x380 PGM + distance tables");
}
BENCHMARK(BM_WorldLoad)->Unit(benchmark::kMillisecond);

void dumpIfAsked() {
  const char* dir = std::getenv("AEROBAT_RENDER_DUMP");
  if (dir == nullptr) return;
  const std::filesystem::path out(dir);
  std::filesystem::create_directories(out);
  const sim::StereoRender r = sim::renderStereoPair(hallway(), sim::CameraOptions{}, kPoses[0].p, kPoses[0].yaw);
  sim::writePgm(out / "hallway_left.pgm", r.frame.left.width, r.frame.left.height, r.frame.left.pixels);
  sim::writePgm(out / "hallway_right.pgm", r.frame.right.width, r.frame.right.height, r.frame.right.pixels);
  const core::ImageU8 d = sim::disparityToU8(r.truth.disparity, 16.0);
  sim::writePgm(out / "hallway_disparity.pgm", d.width, d.height, d.pixels);
  std::cerr << "wrote hallway start view to " << out << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  dumpIfAsked();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
