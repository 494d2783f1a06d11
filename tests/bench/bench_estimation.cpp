// S-UKF-LG cost per stereo frame and per IMU sample (DESIGN.md §7: estimator update p99 <= 10 ms
// per frame on the 2-core machine). Input: the 9 s hallway corner flight of the estimation
// tests (6 m/s, 3 m/s through the turn), rendered once up front, with the thesis IMU noise.
//   BM_FrontEnd       image front end per frame (FAST on the grid, KLT, RANSAC, stereo KLT)
//   BM_FilterUpdate   per frame: propagation to the frame time, clone augmentation, MSCKF
//                     update (triangulation, UKF-LG Jacobians, null space, gate, Kalman update),
//                     marginalisation -- the front end's features handed in precomputed
//   BM_AddFrame       both together, as the estimation task calls addFrame()
//   BM_ImuSample      addImu() per sample (output path, lagged filter propagation)
// Each records per-call p50 / p99 / max (ms or us) as counters. The image benchmarks run with
// OpenCV's internal threading off (arg 0: cv::setNumThreads(0), what a pinned real-time task
// should use) and at OpenCV's default (arg 1; KLT spreads its points over the cores). Worlds are found through
// AEROBAT_SOURCE_DIR, the current directory or the binary's path.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include "aerobat/core/rotation.hpp"
#include "aerobat/estimation/s_ukf_lg.hpp"
#include "aerobat/estimation/stereo_front_end.hpp"
#include "aerobat/sim/imu_model.hpp"
#include "aerobat/sim/stereo_camera.hpp"
#include "aerobat/sim/world.hpp"

#include <opencv2/core/utility.hpp>

namespace {

using namespace aerobat;
using Clock = std::chrono::steady_clock;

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

/// Per-call latency percentiles as counters.
class Latencies {
 public:
  explicit Latencies(double unit_per_s, const char* unit) : scale_(unit_per_s), unit_(unit) {}
  void add(Clock::duration d) { v_.push_back(std::chrono::duration<double>(d).count() * scale_); }
  void report(benchmark::State& state) {
    if (v_.empty()) return;
    std::sort(v_.begin(), v_.end());
    const auto at = [&](double q) { return v_[std::min(v_.size() - 1, static_cast<std::size_t>(q * v_.size()))]; };
    state.counters[std::string("p50_") + unit_] = at(0.50);
    state.counters[std::string("p99_") + unit_] = at(0.99);
    state.counters[std::string("max_") + unit_] = v_.back();
  }

 private:
  std::vector<double> v_;
  double scale_;
  const char* unit_;
};

/// Smooth kinematic flight: east at 6 m/s, slowing to 3 m/s through the left corner of the
/// hallway, north at 6 m/s (same profile as tests/estimation/flight_fixture.hpp).
struct Truth {
  Eigen::Matrix3d R_BtoW;
  Eigen::Vector3d p_W, v_W, f_B, omega_B;
  double yaw;
};

double ramp(double t, double t0, double d, double delta, double& rate) {
  const double tau = (t - t0) / d;
  rate = 0.0;
  if (tau <= 0.0) return 0.0;
  if (tau >= 1.0) return delta;
  constexpr double k2Pi = 6.283185307179586;
  rate = delta * (1.0 - std::cos(k2Pi * tau)) / d;
  return delta * (tau - std::sin(k2Pi * tau) / k2Pi);
}

std::vector<Truth> flyCorner(double duration_s, double dt) {
  std::vector<Truth> out;
  Eigen::Vector2d p(5.0, 9.6);
  Eigen::Vector2d v_prev = Eigen::Vector2d::Zero();
  for (int k = 0; k * dt <= duration_s + 1e-9; ++k) {
    const double t = k * dt;
    double r1, r2, rp;
    const double V = 6.0 + ramp(t, 2.9, 1.2, -3.0, r1) + ramp(t, 5.75, 1.4, 3.0, r2);
    const double psi = ramp(t, 4.65, 1.4, 1.5707963267948966, rp);
    const Eigen::Vector2d v(V * std::cos(psi), V * std::sin(psi));
    if (k > 0) p += 0.5 * dt * (v + v_prev);
    const Eigen::Vector2d a = (V * rp) * Eigen::Vector2d(-std::sin(psi), std::cos(psi)) +
                              (r1 + r2) * Eigen::Vector2d(std::cos(psi), std::sin(psi));
    v_prev = v;
    Truth s;
    const double roll = std::atan(V * rp / 9.81), pitch = -0.08;
    s.R_BtoW = core::eulerToRotation<double>(Eigen::Vector3d(roll, pitch, psi));
    s.p_W << p, 1.5;
    s.v_W << v, 0.0;
    s.f_B = s.R_BtoW.transpose() * Eigen::Vector3d(a.x(), a.y(), 9.81);
    s.omega_B = core::eulerRateToBodyRate<double>(Eigen::Vector3d(roll, pitch, psi)) * Eigen::Vector3d(0, 0, rp);
    s.yaw = psi;
    out.push_back(s);
  }
  return out;
}

/// The flight's sensor data, built once: IMU samples at 100 Hz and stereo frames at 30 Hz.
struct Recording {
  std::vector<core::ImuSample> imu;
  std::vector<std::shared_ptr<core::StereoFrame>> frames;  ///< frames[i] at imu[frame_at[i]]
  std::vector<std::size_t> frame_at;
  std::vector<estimation::FeatureFrame> features;  ///< the front end's output per frame
  estimation::NavState start;
};

const Recording& recording() {
  static const Recording rec = [] {
    Recording r;
    const sim::World world = sim::World::loadFile(worldPath("hallway"));
    sim::StereoCamera camera(world, sim::CameraOptions{}, 1);
    sim::ImuModel imu(sim::ImuOptions{}, 1);
    const std::vector<Truth> truth = flyCorner(9.0, 0.01);
    const core::TimeNs period = core::periodFromRateHz(30.0);
    core::TimeNs next = 0;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      const core::TimeNs t = static_cast<core::TimeNs>(k) * 10 * core::kNsPerMs;
      r.imu.push_back(imu.measure(t, truth[k].f_B, truth[k].omega_B));
      if (t >= next) {
        next += period;
        r.frames.push_back(camera.render(t, truth[k].p_W, truth[k].yaw));
        r.frame_at.push_back(k);
      }
    }
    estimation::StereoFrontEnd fe(estimation::FrontEndOptions{});
    for (const auto& f : r.frames) r.features.push_back(fe.process(*f));
    r.start.R_BtoW = truth[0].R_BtoW;
    r.start.v_W = truth[0].v_W;
    r.start.p_W = truth[0].p_W;
    return r;
  }();
  return rec;
}

/// cv::setNumThreads for the benchmark's scope: arg 0 = sequential, 1 = OpenCV's default.
class OpenCvThreads {
 public:
  explicit OpenCvThreads(const benchmark::State& state) : saved_(cv::getNumThreads()) {
    cv::setNumThreads(state.range(0) == 0 ? 0 : -1);
  }
  ~OpenCvThreads() { cv::setNumThreads(saved_); }
  OpenCvThreads(const OpenCvThreads&) = delete;
  OpenCvThreads& operator=(const OpenCvThreads&) = delete;

 private:
  int saved_;
};

void BM_FrontEnd(benchmark::State& state) {
  const Recording& rec = recording();
  const OpenCvThreads threads(state);
  estimation::StereoFrontEnd fe(estimation::FrontEndOptions{});
  estimation::FeatureFrame out;
  Latencies lat(1e3, "ms");
  std::size_t i = 0;
  for (auto _ : state) {
    if (i == rec.frames.size()) {
      i = 0;
      fe.reset();
    }
    const auto t0 = Clock::now();
    fe.process(*rec.frames[i++], out);
    lat.add(Clock::now() - t0);
    benchmark::DoNotOptimize(out.features.data());
  }
  lat.report(state);
  state.SetLabel(state.range(0) == 0 ? "320x240 pair, 150 features, OpenCV sequential"
                                     : "320x240 pair, 150 features, OpenCV threads");
}
BENCHMARK(BM_FrontEnd)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// One whole flight per iteration; per-frame and per-sample latencies as counters.
void runFlight(benchmark::State& state, bool with_front_end) {
  const Recording& rec = recording();
  Latencies frame_lat(1e3, "ms");
  std::size_t clones_max = 0;
  std::uint64_t used = 0, frames = 0;
  for (auto _ : state) {
    estimation::SUkfLg filter;
    filter.reset(rec.start);
    std::size_t f = 0;
    for (std::size_t k = 0; k < rec.imu.size(); ++k) {
      filter.addImu(rec.imu[k]);
      if (f < rec.frame_at.size() && rec.frame_at[f] == k) {
        const auto t0 = Clock::now();
        if (with_front_end) {
          filter.addFrame(*rec.frames[f]);
        } else {
          filter.addLandmarks(rec.features[f]);
        }
        frame_lat.add(Clock::now() - t0);
        ++f;
      }
    }
    clones_max = std::max(clones_max, filter.filterState().clones.size());
    used += filter.stats().features_used;
    frames += filter.stats().frames_processed;
    benchmark::DoNotOptimize(filter.current().p_W.data());
  }
  frame_lat.report(state);
  state.counters["features_per_frame"] = static_cast<double>(used) / static_cast<double>(std::max<std::uint64_t>(frames, 1));
  state.counters["clones"] = static_cast<double>(clones_max);
  state.SetLabel("9 s flight per iteration; counters per frame");
}

void BM_FilterUpdate(benchmark::State& state) { runFlight(state, false); }
BENCHMARK(BM_FilterUpdate)->Unit(benchmark::kMillisecond);

void BM_AddFrame(benchmark::State& state) {
  const OpenCvThreads threads(state);
  runFlight(state, true);
}
BENCHMARK(BM_AddFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_ImuSample(benchmark::State& state) {
  const Recording& rec = recording();
  Latencies lat(1e6, "us");
  for (auto _ : state) {
    estimation::SUkfLg filter;
    filter.reset(rec.start);
    std::size_t f = 0;
    for (std::size_t k = 0; k < rec.imu.size(); ++k) {
      const auto t0 = Clock::now();
      filter.addImu(rec.imu[k]);
      lat.add(Clock::now() - t0);
      if (f < rec.frame_at.size() && rec.frame_at[f] == k) filter.addLandmarks(rec.features[f++]);
    }
    benchmark::DoNotOptimize(filter.current().p_W.data());
  }
  lat.report(state);
  state.SetLabel("9 s flight per iteration; counters per sample, window full");
}
BENCHMARK(BM_ImuSample)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
