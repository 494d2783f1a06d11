#pragma once
/// \file estimation_task.hpp
/// The `estimation` task: runs the mission's estimator on the IMU stream (and, for S-UKF-LG,
/// camera frames) and publishes the state estimate to control, planning and mapping.
/// `truth` passes the simulator's state through; `imu` is the dead-reckoning baseline.
/// Actuator entries (deflections, thrust) come from servo feedback in every mode.

#include <memory>

#include "aerobat/apps/channels.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/estimation/estimator.hpp"
#include "aerobat/middleware/task.hpp"

namespace aerobat::apps {

class EstimationTask final : public middleware::Task {
 public:
  EstimationTask(const Mission& mission, Channels& channels);
  void step(core::TimeNs t_release_ns) override;
  void commit(core::TimeNs t_visible_ns) override;

 private:
  const Mission& mission_;
  Channels& ch_;
  std::unique_ptr<estimation::Estimator> estimator_;  ///< null for truth
  bool initialised_ = false;
  EstimateMsg pending_;
  bool have_pending_ = false;
  std::uint64_t seq_ = 0;
};

}  // namespace aerobat::apps
