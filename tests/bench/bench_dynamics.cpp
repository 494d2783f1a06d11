// Cost of the flat-plate dynamics: one derivative in double, one full 16x20 Jacobian through
// ceres::Jet<double, 20> (what direct transcription and TVLQR pay per knot), and one sim step.
#include <cstdlib>
#include <filesystem>

#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include "aerobat/model/airframe.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"
#include "aerobat/model/integrator.hpp"
#include "aerobat/model/trim.hpp"

namespace {

using aerobat::core::InputVector;
using aerobat::core::StateVector;
namespace model = aerobat::model;

const model::AirframeParams& edge540() {
  static const model::AirframeParams a = [] {
    const char* env = std::getenv("AEROBAT_SOURCE_DIR");
    const std::filesystem::path root =
        env ? std::filesystem::path(env)
            : std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
    return model::loadAirframe(root / "config/airframes/edge540.yaml");
  }();
  return a;
}

/// A manoeuvring state: trimmed at 6 m/s, then rolled, yawed and pitched at high rates.
void manoeuvre(StateVector& x, InputVector& u) {
  const model::TrimResult t = model::trimLevelFlight(edge540(), 6.0);
  x = t.x;
  u = t.u;
  x.segment<3>(aerobat::core::sx::kOmega) << 2.0, -1.0, 0.5;
  x.segment<3>(aerobat::core::sx::kDefl) << 0.2, -0.3, 0.1;
  x[aerobat::core::sx::kVel + 1] = 1.0;
  u.head<3>() << 3.0, -2.0, 1.0;
}

void BM_DerivativeDouble(benchmark::State& state) {
  const model::FixedWingDynamics dyn(edge540());
  StateVector x;
  InputVector u;
  manoeuvre(x, u);
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    StateVector xd = dyn.derivative<double>(x, u);
    benchmark::DoNotOptimize(xd);
  }
  state.counters["surfaces"] = static_cast<double>(edge540().surfaces.size());
}
BENCHMARK(BM_DerivativeDouble);

void BM_JacobianJet20(benchmark::State& state) {
  using Jet = ceres::Jet<double, 20>;
  const model::FixedWingDynamics dyn(edge540());
  StateVector x;
  InputVector u;
  manoeuvre(x, u);
  aerobat::core::StateVec<Jet> xj;
  aerobat::core::InputVec<Jet> uj;
  for (int i = 0; i < 16; ++i) xj[i] = Jet(x[i], i);
  for (int i = 0; i < 4; ++i) uj[i] = Jet(u[i], 16 + i);
  for (auto _ : state) {
    benchmark::DoNotOptimize(xj);
    aerobat::core::StateVec<Jet> f = dyn.derivative<Jet>(xj, uj);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_JacobianJet20);

void BM_Rk4Step(benchmark::State& state) {
  const model::FixedWingDynamics dyn(edge540());
  const int substeps = static_cast<int>(state.range(0));
  StateVector x;
  InputVector u;
  manoeuvre(x, u);
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    StateVector next = model::rk4Step(dyn, x, u, 0.01, substeps);
    benchmark::DoNotOptimize(next);
  }
  state.counters["substeps"] = substeps;
}
BENCHMARK(BM_Rk4Step)->Arg(1)->Arg(4);

void BM_TrimLevelFlight(benchmark::State& state) {
  for (auto _ : state) {
    model::TrimResult t = model::trimLevelFlight(edge540(), 6.0);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_TrimLevelFlight)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
