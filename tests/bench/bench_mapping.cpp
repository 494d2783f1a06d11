// Mapping costs (thesis ch. 6; DESIGN.md §7 goal: stereo mapping update p99 <= 15 ms per frame):
// - map update per LIDAR scan (OctoMap insertion + incremental 2D slice), and with the
//   distance field (MapSnapshot::build) the mapping task adds per published map;
// - map update per stereo frame: disparity, cloud + filters, insertion, slice, distance field,
//   for StereoBM and StereoSGBM, next to OcTree::insertPointCloud of the raw, unfiltered cloud
//   (the baseline the filters are measured against);
// - disparity accuracy vs the renderer's truth and time per frame, BM vs SGBM;
// - frontier search and map prediction on a partly observed hallway map.
// Every benchmark records per-call p50 / p99 / max (µs) as counters. Sensor data are rendered
// before timing starts. Worlds are found through AEROBAT_SOURCE_DIR or the current directory.
// AEROBAT_BENCH_CV_THREADS=N sets cv::setNumThreads(N) first (default: OpenCV's choice).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>
#include <opencv2/core.hpp>

#include "aerobat/apps/sim_true_world.hpp"
#include "aerobat/mapping/frontier_search.hpp"
#include "aerobat/mapping/map_predictor.hpp"
#include "aerobat/mapping/map_snapshot.hpp"
#include "aerobat/mapping/octomap_mapper.hpp"
#include "aerobat/mapping/stereo_reconstruction.hpp"
#include "aerobat/model/camera_rig.hpp"
#include "aerobat/sim/lidar_model.hpp"
#include "aerobat/sim/stereo_camera.hpp"
#include "aerobat/sim/world.hpp"

namespace {

using namespace aerobat;
using Clock = std::chrono::steady_clock;
using mapping::CellState;

/// Per-call latency percentiles as counters.
class Latencies {
 public:
  void add(Clock::duration d) { us_.push_back(std::chrono::duration<double, std::micro>(d).count()); }
  void report(benchmark::State& state, const std::string& prefix = "") {
    if (us_.empty()) return;
    std::sort(us_.begin(), us_.end());
    const auto at = [&](double q) { return us_[std::min(us_.size() - 1, static_cast<std::size_t>(q * us_.size()))]; };
    state.counters[prefix + "p50_us"] = at(0.50);
    state.counters[prefix + "p99_us"] = at(0.99);
    if (prefix.empty()) state.counters["max_us"] = us_.back();
  }

 private:
  std::vector<double> us_;
};

/// CPU time of this thread: with AEROBAT_BENCH_CV_THREADS=1 all of the work, without the
/// time other processes on the shared cores took from us.
Clock::duration threadCpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
}

std::filesystem::path worldPath(const std::string& name) {
  const std::filesystem::path rel = std::filesystem::path("config") / "worlds" / (name + ".yaml");
  if (const char* dir = std::getenv("AEROBAT_SOURCE_DIR")) {
    if (std::filesystem::exists(std::filesystem::path(dir) / rel)) return std::filesystem::path(dir) / rel;
  }
  return rel;
}

const sim::World& hallway() {
  static const sim::World w = sim::World::loadFile(worldPath("hallway"));
  return w;
}

mapping::SliceGeometry geometry() { return {hallway().width(), hallway().height(), hallway().origin()}; }

struct Pose {
  Eigen::Vector3d p;
  double yaw;
};

/// The thesis hallway mission flown at `spacing_m` per sample: along the first corridor, up
/// the second, along the third towards the goal, at 1.5 m.
std::vector<Pose> flight(double spacing_m) {
  const std::vector<Eigen::Vector2d> w = {{8.0, 9.6}, {31.6, 9.6}, {31.6, 28.4}, {47.0, 28.4}};
  std::vector<Pose> poses;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const Eigen::Vector2d d = w[i + 1] - w[i];
    const double yaw = std::atan2(d.y(), d.x());
    const int n = static_cast<int>(d.norm() / spacing_m);
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d p = w[i] + d * (k * spacing_m / d.norm());
      poses.push_back({Eigen::Vector3d(p.x(), p.y(), 1.5), yaw});
    }
  }
  return poses;
}

/// A scan with the pose it was taken from (a scan carries none).
struct PosedScan {
  core::LidarScan scan;
  Pose pose;
};

/// LIDAR scans along the flight at 100 Hz and 5 m/s.
const std::vector<PosedScan>& scans() {
  static const std::vector<PosedScan> s = [] {
    sim::LidarModel lidar(hallway(), sim::LidarOptions{}, 1);
    std::vector<PosedScan> out;
    for (const Pose& p : flight(0.05)) out.push_back({lidar.scan(0, p.p, p.yaw), p});
    return out;
  }();
  return s;
}

/// A frame with the left camera pose it was rendered from (a frame carries none).
struct PosedFrame {
  std::shared_ptr<core::StereoFrame> frame;
  model::CameraPose cam;
};

/// Stereo frames along the flight, 0.3 m apart (at 5 m/s the camera's 30 Hz gives 0.17 m).
const std::vector<PosedFrame>& frames() {
  static const std::vector<PosedFrame> f = [] {
    sim::StereoCamera cam(hallway(), sim::CameraOptions{}, 1);
    std::vector<PosedFrame> out;
    for (const Pose& p : flight(0.3)) out.push_back({cam.render(0, p.p, p.yaw), model::StereoRig::leftPose(p.p, p.yaw)});
    return out;
  }();
  return f;
}

void setCvThreads() {
  static const bool done = [] {
    if (const char* n = std::getenv("AEROBAT_BENCH_CV_THREADS")) cv::setNumThreads(std::atoi(n));
    return true;
  }();
  (void)done;
}

// --- LIDAR ---

void BM_LidarScanUpdate(benchmark::State& state) {
  const auto& s = scans();
  mapping::OctomapMapper mapper;
  (void)mapper.slice(geometry());
  Latencies lat;
  std::size_t i = 0;
  for (auto _ : state) {
    if (i == s.size()) {  // flown the whole mission: start a new map (outside the timing)
      state.PauseTiming();
      mapper.clear();
      (void)mapper.slice(geometry());
      i = 0;
      state.ResumeTiming();
    }
    const auto t0 = Clock::now();
    const PosedScan& ps = s[i++];
    (void)mapper.insertLidarScan(ps.scan, ps.pose.p, ps.pose.yaw);
    const mapping::OccupancyGrid2D& g = mapper.slice(geometry());
    lat.add(Clock::now() - t0);
    benchmark::DoNotOptimize(g.cells().data());
  }
  lat.report(state);
  state.counters["scans_in_mission"] = static_cast<double>(s.size());
}
BENCHMARK(BM_LidarScanUpdate)->Unit(benchmark::kMicrosecond);

/// Insertion + slice + distance field: what a scan that is also published costs.
void BM_LidarScanUpdateWithSnapshot(benchmark::State& state) {
  const auto& s = scans();
  mapping::OctomapMapper mapper;
  (void)mapper.slice(geometry());
  Latencies lat;
  std::size_t i = 0;
  std::uint64_t seq = 0;
  for (auto _ : state) {
    if (i == s.size()) {
      state.PauseTiming();
      mapper.clear();
      (void)mapper.slice(geometry());
      i = 0;
      state.ResumeTiming();
    }
    const auto t0 = Clock::now();
    const PosedScan& ps = s[i++];
    (void)mapper.insertLidarScan(ps.scan, ps.pose.p, ps.pose.yaw);
    auto snap = mapping::MapSnapshot::build(mapper.slice(geometry()), mapping::UnknownPolicy::kOccupied, 0, ++seq);
    lat.add(Clock::now() - t0);
    benchmark::DoNotOptimize(snap);
  }
  lat.report(state);
}
BENCHMARK(BM_LidarScanUpdateWithSnapshot)->Unit(benchmark::kMillisecond);

// --- stereo ---

mapping::StereoReconstructionOptions stereoOptions(int matcher) {
  mapping::StereoReconstructionOptions o;
  o.matcher = matcher == 0 ? mapping::StereoMatcher::kBlockMatching : mapping::StereoMatcher::kSemiGlobal;
  o.block_size = matcher == 0 ? 11 : 5;
  return o;
}

/// The whole stereo update per frame, with per-stage percentiles. Arg: 0 = BM, 1 = SGBM.
void BM_StereoFrameUpdate(benchmark::State& state) {
  setCvThreads();
  const auto& f = frames();
  mapping::StereoReconstruction rec(stereoOptions(static_cast<int>(state.range(0))));
  mapping::OctomapMapper mapper;
  (void)mapper.slice(geometry());
  mapping::StereoCloud cloud;
  mapping::DisparityImage disparity;
  Latencies total, no_field, cpu, t_disp, t_process, t_insert, t_slice, t_field;
  std::size_t i = 0;
  std::uint64_t seq = 0;
  double hits = 0.0;
  for (auto _ : state) {
    if (i == f.size()) {
      state.PauseTiming();
      mapper.clear();
      (void)mapper.slice(geometry());
      i = 0;
      state.ResumeTiming();
    }
    const core::StereoFrame& frame = *f[i].frame;
    const model::CameraPose& cam = f[i++].cam;
    // The disparity alone (the same matching process() runs first), to split the stages.
    const auto t0 = Clock::now();
    (void)rec.computeDisparity(frame, cam.R_CtoW, disparity);
    const auto t1 = Clock::now();
    const auto c1 = threadCpuNow();
    (void)rec.process(frame, cam.R_CtoW, cam.p_CinW, cloud);  // disparity + reprojection, filters, voxel grid
    const auto t2 = Clock::now();
    (void)mapper.insertStereoCloud(cloud);
    const auto t3 = Clock::now();
    const mapping::OccupancyGrid2D& g = mapper.slice(geometry());
    const auto t4 = Clock::now();
    auto snap = mapping::MapSnapshot::build(g, mapping::UnknownPolicy::kOccupied, 0, ++seq);
    const auto t5 = Clock::now();
    cpu.add(threadCpuNow() - c1);
    benchmark::DoNotOptimize(snap);
    // The frame update is process (disparity, reprojection, filters, voxel grid) + insert +
    // slice + field; the separate disparity call above only splits the stages (excluded).
    total.add((t2 - t1) + (t5 - t2));
    no_field.add(t4 - t1);
    t_disp.add(t1 - t0);
    t_process.add(t2 - t1);
    t_insert.add(t3 - t2);
    t_slice.add(t4 - t3);
    t_field.add(t5 - t4);
    hits += cloud.stats.hits;
  }
  total.report(state);
  no_field.report(state, "nofield_");
  cpu.report(state, "cpu_");
  t_disp.report(state, "disparity_");
  t_process.report(state, "process_");
  t_insert.report(state, "insert_");
  t_slice.report(state, "slice_");
  t_field.report(state, "field_");
  state.counters["hits_per_frame"] = hits / static_cast<double>(state.iterations());
  state.counters["cv_threads"] = cv::getNumThreads();
}
BENCHMARK(BM_StereoFrameUpdate)->Arg(0)->Arg(1)->ArgName("sgbm")->Unit(benchmark::kMillisecond);

/// Baseline: the raw, unfiltered cloud (every valid disparity of the matched rows, in W) given
/// to OcTree::insertPointCloud directly (no slice, no voxel grid, no projection).
void BM_StereoRawInsertPointCloud(benchmark::State& state) {
  setCvThreads();
  const auto& f = frames();
  mapping::StereoReconstruction rec(stereoOptions(0));
  octomap::OcTree tree(0.1);
  std::vector<Eigen::Vector3f> raw;
  octomap::Pointcloud pc;
  Latencies total, t_insert;
  std::size_t i = 0;
  double points = 0.0;
  for (auto _ : state) {
    if (i == f.size()) {
      state.PauseTiming();
      tree.clear();
      i = 0;
      state.ResumeTiming();
    }
    const core::StereoFrame& frame = *f[i].frame;
    const model::CameraPose& cam = f[i++].cam;
    const auto t0 = Clock::now();
    (void)rec.rawCloud(frame, cam.R_CtoW, cam.p_CinW, raw);
    pc.clear();
    pc.reserve(raw.size());
    for (const Eigen::Vector3f& p : raw) pc.push_back(p.x(), p.y(), p.z());
    const auto t1 = Clock::now();
    tree.insertPointCloud(pc, octomap::point3d(static_cast<float>(cam.p_CinW.x()), static_cast<float>(cam.p_CinW.y()),
                                               static_cast<float>(cam.p_CinW.z())));
    const auto t2 = Clock::now();
    total.add(t2 - t0);
    t_insert.add(t2 - t1);
    points += static_cast<double>(raw.size());
  }
  total.report(state);
  t_insert.report(state, "insert_");
  state.counters["points_per_frame"] = points / static_cast<double>(state.iterations());
}
BENCHMARK(BM_StereoRawInsertPointCloud)->Unit(benchmark::kMillisecond)->Iterations(60);

/// Disparity only, with accuracy against the renderer's truth (pixels with a true disparity
/// above 1 px in the matched rows, right of the search range). Arg: 0 = BM, 1 = SGBM.
void BM_StereoDisparityAccuracy(benchmark::State& state) {
  setCvThreads();
  sim::StereoCamera cam(hallway(), sim::CameraOptions{}, 2);
  std::vector<std::shared_ptr<core::StereoFrame>> fs;
  std::vector<sim::StereoTruth> truths;
  const std::vector<Pose> all = flight(1.0);
  for (std::size_t k = 0; k < all.size(); k += 4) {
    truths.emplace_back();
    fs.push_back(cam.render(0, all[k].p, all[k].yaw, &truths.back()));
  }
  const mapping::StereoReconstructionOptions o = stereoOptions(static_cast<int>(state.range(0)));
  mapping::StereoReconstruction rec(o);
  mapping::DisparityImage d;
  Latencies lat;
  std::vector<double> errors;
  double total = 0.0, bad = 0.0;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % fs.size();
    const auto t0 = Clock::now();
    (void)rec.computeDisparity(*fs[k], model::StereoRig::leftPose(all[4 * k].p, all[4 * k].yaw).R_CtoW, d);
    lat.add(Clock::now() - t0);
    if (i > fs.size()) continue;  // accuracy once per frame
    state.PauseTiming();
    for (int r = d.row_first; r < d.row_last; ++r) {
      for (int c = o.num_disparities; c < d.width; ++c) {
        const float td = truths[k].disparity.at(r, c);
        if (!(td > 1.0F)) continue;
        total += 1.0;
        if (d.at(r, c) < 0.0F) continue;
        errors.push_back(std::abs(d.at(r, c) - td));
        bad += errors.back() > 1.0 ? 1.0 : 0.0;
      }
    }
    state.ResumeTiming();
  }
  lat.report(state);
  if (!errors.empty()) {
    std::sort(errors.begin(), errors.end());
    double sum = 0.0;
    for (const double e : errors) sum += e;
    state.counters["valid_frac"] = static_cast<double>(errors.size()) / total;
    state.counters["err_mean_px"] = sum / static_cast<double>(errors.size());
    state.counters["err_median_px"] = errors[errors.size() / 2];
    state.counters["err_p95_px"] = errors[errors.size() * 95 / 100];
    state.counters["bad1px_frac"] = bad / static_cast<double>(errors.size());
  }
  state.counters["frames"] = static_cast<double>(fs.size());
}
BENCHMARK(BM_StereoDisparityAccuracy)->Arg(0)->Arg(1)->ArgName("sgbm")->Unit(benchmark::kMillisecond);

// --- frontier search and prediction on a partly observed map ---

/// The map after flying the first `fraction` of the mission with the LIDAR.
mapping::OccupancyGrid2D observedMap(double fraction, Pose* vehicle) {
  const auto& s = scans();
  const auto n = static_cast<std::size_t>(fraction * static_cast<double>(s.size()));
  mapping::OctomapMapper mapper;
  for (std::size_t i = 0; i < n; ++i) (void)mapper.insertLidarScan(s[i].scan, s[i].pose.p, s[i].pose.yaw);
  *vehicle = s[n - 1].pose;
  return mapper.slice(geometry());
}

void BM_FrontierSearch(benchmark::State& state) {
  Pose v;
  const mapping::OccupancyGrid2D grid = observedMap(0.5, &v);
  mapping::FrontierSearch search;
  mapping::FrontierSet out;
  Latencies lat;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    search.find(grid, v.p.head<2>(), out);
    lat.add(Clock::now() - t0);
    benchmark::DoNotOptimize(out.groups.data());
  }
  lat.report(state);
  state.counters["groups"] = static_cast<double>(out.groups.size());
  state.counters["visited_cells"] = static_cast<double>(out.visited_cells);
  state.counters["grid_cells"] = static_cast<double>(grid.cells().size());
}
BENCHMARK(BM_FrontierSearch)->Unit(benchmark::kMicrosecond);

/// Perfect map prediction over 0.1 s (thesis table 6.2's longest). Arg: 0 = LIDAR (10 scans at
/// 100 Hz), 1 = stereo (3 poses at 30 Hz, 64 rays each).
void BM_MapPrediction(benchmark::State& state) {
  Pose v;
  const mapping::OccupancyGrid2D grid = observedMap(0.5, &v);
  mapping::MapPredictorOptions o;
  const bool stereo = state.range(0) != 0;
  o.sensor = stereo ? mapping::PredictionSensor::kStereo : mapping::PredictionSensor::kLidar;
  o.sensor_rate_hz = stereo ? sim::CameraOptions{}.rate_hz : sim::LidarOptions{}.rate_hz;
  apps::SimTrueWorld view(hallway(), sim::LidarOptions{});
  mapping::MapPredictor predictor(view, o);
  const Eigen::Vector3d dir(std::cos(v.yaw), std::sin(v.yaw), 0.0);
  const auto poses = mapping::MapPredictor::samplePoses(
      [&](double t) { return mapping::SensorPose{v.p + 5.0 * t * dir, v.yaw}; }, 0.1, predictor.sensorRateHz());
  mapping::OccupancyGrid2D predicted;
  Latencies lat;
  double revealed = 0.0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const mapping::PredictionStats st = predictor.predict(grid, poses, predicted);
    lat.add(Clock::now() - t0);
    revealed += st.cells_revealed;
    benchmark::DoNotOptimize(predicted.cells().data());
  }
  lat.report(state);
  state.counters["poses"] = static_cast<double>(poses.size());
  state.counters["cells_revealed"] = revealed / static_cast<double>(state.iterations());
}
BENCHMARK(BM_MapPrediction)->Arg(0)->Arg(1)->ArgName("stereo")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
