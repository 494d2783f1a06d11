#include "aerobat/apps/output_rows.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "aerobat/apps/json_text.hpp"
#include "aerobat/apps/text_escape.hpp"

namespace aerobat::apps {

void writeTrajectoryHeader(std::ostream& f) {
  static const char* kState[] = {"x",  "y",  "z",  "roll", "pitch", "yaw", "da", "de",
                                 "dr", "dt", "vx", "vy",   "vz",    "wx",  "wy", "wz"};
  f << "t";
  for (const char* n : kState) f << ",true_" << n;
  for (const char* n : kState) f << ",est_" << n;
  // Standard deviations of the estimate (sqrt of the published covariance diagonal): attitude
  // as a world-frame rotation error (rad), velocity in W (m/s), position (m); 0 when the
  // estimator keeps no covariance (truth, imu).
  static const char* kSigma[] = {"att_x", "att_y", "att_z", "vel_x", "vel_y", "vel_z", "pos_x", "pos_y", "pos_z"};
  for (const char* n : kSigma) f << ",est_sd_" << n;
  // The newest camera frame's perception figures (EstimateMsg): Σσ and tracked features.
  f << ",est_pos_err_m,u_a,u_e,u_r,u_t,visibility,features_tracked\n";
}

void writeTrajectoryRow(std::ostream& f, const TruthSample& t, const EstimateMsg* est) {
  f << core::nsToSeconds(t.header.t_sample_ns);
  for (int i = 0; i < core::kStateDim; ++i) f << "," << t.x[i];
  for (int i = 0; i < core::kStateDim; ++i) {
    if (est) {
      f << "," << est->x[i];
    } else {
      f << ",";
    }
  }
  for (int i = 0; i < 9; ++i) {
    if (est) {
      f << "," << std::sqrt(std::max(0.0, est->cov_diag[i]));
    } else {
      f << ",";
    }
  }
  if (est) {
    f << "," << (est->x.head<3>() - t.x.head<3>()).norm();
  } else {
    f << ",";
  }
  for (int i = 0; i < core::kInputDim; ++i) f << "," << t.u_applied[i];
  if (est) {
    f << "," << est->visibility << "," << est->features_tracked;
  } else {
    f << ",,";
  }
  f << "\n";
}

void writePlansHeader(std::ostream& f) {
  f << "t,seq,feasible,start_x,start_y,start_z,horizon_rule,horizon_x,horizon_y,horizon_z,horizon_speed_mps,"
       "rrt_reused,rrt_ms,solve_ms,cycle_ms,iterations,max_defect,max_obstacle_violation_m,failure,seed,"
       "features,visibility_first_feasible,visibility,visibility_iterations,recovery,exit_heading,map_age_s\n";
}

void writePlanRow(std::ostream& f, const PlanRecord& pr) {
  const std::string failure = csvField(pr.failure);
  f << core::nsToSeconds(pr.header.t_sample_ns) << "," << pr.header.seq << "," << (pr.feasible ? 1 : 0) << ","
    << pr.start_W.x() << "," << pr.start_W.y() << "," << pr.start_W.z() << "," << pr.horizon_rule << ","
    << pr.horizon_W.x() << "," << pr.horizon_W.y() << "," << pr.horizon_W.z() << "," << pr.horizon_speed_mps << ","
    << (pr.rrt_reused ? 1 : 0) << "," << pr.rrt_ms << "," << pr.solve_ms << "," << pr.cycle_ms << ","
    << pr.iterations << "," << pr.max_defect << "," << pr.max_obstacle_violation_m << "," << failure << ","
    << pr.seed << "," << pr.features << "," << pr.visibility_first_feasible << "," << pr.visibility << ","
    << pr.visibility_iterations << "," << (pr.recovery ? 1 : 0) << ",";
  if (std::isfinite(pr.exit_heading_rad)) f << pr.exit_heading_rad;
  f << "," << pr.map_age_s << "\n";
}

void writeEventLine(std::ostream& f, const core::Event& e) {
  Json j{{"t_s", core::nsToSeconds(e.t_ns)},
         {"kind", std::string(core::eventKindName(e.kind))},
         {"task", std::string(e.taskName())},
         {"cycle", static_cast<unsigned long long>(e.cycle)}};
  if (e.kind == core::EventKind::kDeadlineMiss || e.kind == core::EventKind::kOverrun) {
    j["exec_ms"] = core::nsToMs(e.exec_ns);
    j["deadline_ms"] = core::nsToMs(e.deadline_ns);
  }
  if (e.kind == core::EventKind::kFault) {
    j["fault"] = std::string(core::name(e.fault));
    j["phase"] = std::string(core::name(e.fault_phase));
  }
  j["value"] = e.value;
  j["detail"] = std::string(e.detailText());
  f << jsonText(j) << "\n";
}

}  // namespace aerobat::apps
