#include "aerobat/planning/transcription_options.hpp"

#include <cmath>
#include <sstream>
#include <vector>

namespace aerobat::planning {

StateBox readStateBox(const core::ConfigNode& node, const std::string& key, const StateBox& fallback) {
  const std::vector<double> def(fallback.data(), fallback.data() + core::kStateDim);
  const std::vector<double> v = node.getNumbers(key, def, core::kStateDim);
  StateBox b;
  for (int i = 0; i < core::kStateDim; ++i) {
    if (!(v[i] >= 0.0) || !std::isfinite(v[i])) {
      std::ostringstream os;
      os << "entry " << i << " is " << v[i] << ": box half-widths must be finite and >= 0";
      node.fail(key, os.str());
    }
    b[i] = v[i];
  }
  return b;
}

std::string formatStateBox(const StateBox& b) {
  const Eigen::IOFormat row(Eigen::StreamPrecision, Eigen::DontAlignCols, ", ", ", ", "", "", "[", "]");
  std::ostringstream os;
  os << b.transpose().format(row);
  return os.str();
}

const char* linearSolverName(TranscriptionLinearSolver s) noexcept {
  switch (s) {
    case TranscriptionLinearSolver::kSparseNormalCholesky: return "sparse_normal_cholesky (suitesparse)";
    case TranscriptionLinearSolver::kSparseNormalCholeskyEigen: return "sparse_normal_cholesky (eigen)";
    case TranscriptionLinearSolver::kDenseNormalCholesky: return "dense_normal_cholesky";
    case TranscriptionLinearSolver::kDenseQr: return "dense_qr";
  }
  return "unknown";
}

TranscriptionOptions TranscriptionOptions::fromConfig(const core::ConfigNode& planner) {
  TranscriptionOptions o;
  const TranscriptionOptions d;
  o.solver = planner.getEnum("solver", d.solver, kTranscriptionBackendNames);
  o.knots = static_cast<int>(planner.getInt("knots", d.knots, 2, 100));
  o.h_min_s = planner.getNumber("h_min_s", d.h_min_s, 1e-5, 10.0);
  o.h_max_s = planner.getNumber("h_max_s", d.h_max_s, 1e-5, 10.0);
  if (!(o.h_max_s >= o.h_min_s)) {
    std::ostringstream os;
    os << "value " << o.h_max_s << " must not be below h_min_s (" << o.h_min_s << ")";
    planner.fail("h_max_s", os.str());
  }
  o.final_box = readStateBox(planner, "final_box", d.final_box);
  o.goal_box = readStateBox(planner, "goal_final_box", d.goal_box);
  o.initial_box = readStateBox(planner, "initial_box", d.initial_box);
  o.obstacle_radius_m = planner.getNumber("obstacle_radius_m", d.obstacle_radius_m, 0.0, 10.0);
  o.floor_m = planner.getNumber("floor_m", d.floor_m, -1e4, 1e4);
  o.ceiling_m = planner.getNumber("ceiling_m", d.ceiling_m, -1e4, 1e4);
  if (!(o.ceiling_m > o.floor_m)) {
    std::ostringstream os;
    os << "value " << o.ceiling_m << " must be above floor_m (" << o.floor_m << ")";
    planner.fail("ceiling_m", os.str());
  }
  o.defect_tolerance = planner.getNumber("defect_tolerance", d.defect_tolerance, 1e-12, 1.0);
  o.obstacle_tolerance_m = planner.getNumber("obstacle_tolerance_m", d.obstacle_tolerance_m, 0.0, 1.0);
  o.max_iterations = static_cast<int>(planner.getInt("max_iterations", d.max_iterations, 1, 10'000));
  o.al_rounds = static_cast<int>(planner.getInt("al_rounds", d.al_rounds, 1, 100));
  o.max_solve_ms = planner.getNumber("max_solve_ms", d.max_solve_ms, 0.0, 60'000.0);
  o.hopeless_infeasibility = planner.getNumber("hopeless_infeasibility", d.hopeless_infeasibility, 0.0, 1e6);
  o.hopeless_after_rounds = static_cast<int>(planner.getInt("hopeless_after_rounds", d.hopeless_after_rounds, 1, 100));
  o.near_feasible_rounds = static_cast<int>(planner.getInt("near_feasible_rounds", d.near_feasible_rounds, 0, 100));
  o.near_feasible_infeasibility =
      planner.getNumber("near_feasible_infeasibility", d.near_feasible_infeasibility, 0.0, 1e6);
  o.warm_start = planner.get<bool>("warm_start", d.warm_start);
  o.visibility = VisibilityOptions::fromConfig(planner);
  return o;
}

void TranscriptionOptions::validate() const {
  auto fail = [](const std::string& what) { throw core::ConfigError("transcription options: " + what); };
  if (knots < 2) fail("knots must be >= 2");
  if (!(h_min_s > 0.0) || !(h_max_s >= h_min_s)) fail("need 0 < h_min_s <= h_max_s");
  if (!(final_box.minCoeff() >= 0.0) || !(goal_box.minCoeff() >= 0.0) || !(initial_box.minCoeff() >= 0.0)) {
    fail("boxes must be >= 0");
  }
  if (!(defect_scale.minCoeff() > 0.0)) fail("defect_scale must be > 0");
  if (!(obstacle_radius_m >= 0.0)) fail("obstacle_radius_m must be >= 0");
  if (!(ceiling_m > floor_m)) fail("ceiling_m must be above floor_m");
  if (!(defect_tolerance > 0.0) || !(obstacle_tolerance_m >= 0.0)) fail("tolerances must be positive");
  if (max_iterations < 1 || al_rounds < 1) fail("max_iterations and al_rounds must be >= 1");
  if (!(max_solve_ms >= 0.0)) fail("max_solve_ms must be >= 0");
  if (!(hopeless_infeasibility >= 0.0) || hopeless_after_rounds < 1) {
    fail("need hopeless_infeasibility >= 0 and hopeless_after_rounds >= 1");
  }
  if (near_feasible_rounds < 0 || !(near_feasible_infeasibility >= 0.0)) {
    fail("need near_feasible_rounds >= 0 and near_feasible_infeasibility >= 0");
  }
  if (!(obstacle_scale_m > 0.0) || !(mu_initial > 0.0) || !(mu_growth >= 1.0) || !(mu_max >= mu_initial)) {
    fail("need obstacle_scale_m > 0, mu_initial > 0, mu_growth >= 1, mu_max >= mu_initial");
  }
  if (!(pitch_margin_rad > 0.0 && pitch_margin_rad < 1.5)) fail("pitch_margin_rad must be in (0, 1.5)");
  visibility.validate();
}

std::string TranscriptionOptions::describe() const {
  std::ostringstream os;
  os << "transcription: Hermite-Simpson, N " << knots << ", h in [" << h_min_s << ", " << h_max_s << "] s\n"
     << "  final box " << formatStateBox(final_box) << "\n  goal box " << formatStateBox(goal_box) << "\n  initial box " << formatStateBox(initial_box) << "\n"
     << "  obstacle radius ";
  if (obstacle_radius_m > 0.0) {
    os << obstacle_radius_m << " m";
  } else {
    os << "= airframe collision radius";
  }
  os << ", z in [" << floor_m << ", " << ceiling_m << "] m (minus radius)\n"
     << "  feasible when scaled defect <= " << defect_tolerance << " and violation <= " << obstacle_tolerance_m
     << " m\n  solver: ";
  if (solver == TranscriptionBackend::kIpopt) {
    os << "Ipopt (interior point, MUMPS, limited-memory Hessian), " << al_rounds * max_iterations
       << " iterations, time cap ";
  } else {
    os << "Ceres LM (" << linearSolverName(linear_solver) << "), " << al_rounds << " augmented-Lagrangian rounds x "
       << max_iterations << " iterations";
    if (hopeless_infeasibility > 0.0) {
      os << ", ended after " << hopeless_after_rounds << " when infeasibility > " << hopeless_infeasibility;
    }
    if (near_feasible_rounds > 0) {
      os << ", up to " << near_feasible_rounds << " more when <= " << near_feasible_infeasibility;
    }
    os << ", time cap ";
  }
  if (max_solve_ms > 0.0) {
    os << max_solve_ms << " ms";
  } else {
    os << "none";
  }
  os << ", warm start " << (warm_start ? "on" : "off") << "\n  " << visibility.describe();
  return os.str();
}

}  // namespace aerobat::planning
