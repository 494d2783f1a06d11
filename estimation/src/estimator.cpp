#include "aerobat/estimation/estimator.hpp"

namespace aerobat::estimation {

const char* healthName(EstimatorHealth h) noexcept {
  switch (h) {
    case EstimatorHealth::kUninitialised: return "uninitialised";
    case EstimatorHealth::kOk: return "ok";
    case EstimatorHealth::kDiverged: return "diverged";
  }
  return "unknown";
}

const char* reasonName(DivergenceReason r) noexcept {
  switch (r) {
    case DivergenceReason::kNone: return "none";
    case DivergenceReason::kNonFiniteState: return "non-finite state";
    case DivergenceReason::kCovarianceNotPositive: return "covariance not positive semi-definite";
    case DivergenceReason::kCovarianceExploded: return "position covariance exploded";
  }
  return "unknown";
}

}  // namespace aerobat::estimation
