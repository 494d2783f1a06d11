#pragma once
/// \file imu_dead_reckoning.hpp
/// Naive IMU integration, the thesis' baseline (§5.2.2, the green aircraft): attitude from the
/// gyro, velocity and position from the accelerometer plus gravity, no bias estimation, no
/// correction. It drifts; that is the point of comparing it with S-UKF-LG.

#include "aerobat/estimation/estimator.hpp"

namespace aerobat::estimation {

class ImuDeadReckoning final : public Estimator {
 public:
  void reset(const NavState& initial) override;
  void addImu(const core::ImuSample& sample) override;
  [[nodiscard]] NavState current() const override { return state_; }

 private:
  NavState state_;
  bool initialised_ = false;
};

}  // namespace aerobat::estimation
