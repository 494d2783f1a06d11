#include "aerobat/planning/visibility_cost.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include <ceres/ceres.h>

namespace aerobat::planning {

VisibilityCost::VisibilityCost(std::vector<Eigen::Vector3d> features_W, const VisibilityOptions& options)
    : features_W_(std::move(features_W)), shape_(VisibilityShape::from(options)) {
  const auto cap = static_cast<std::size_t>(std::max(options.max_features, 0));
  if (features_W_.size() > cap) features_W_.resize(cap);
}

double VisibilityCost::visibilitySum(const core::StateVector& x) const {
  const double* p = x.data() + core::sx::kPos;
  const double yaw = x[core::sx::kEuler + 2];
  double sum = 0.0;
  for (const auto& l : features_W_) sum += visibility(p, yaw, l, shape_);
  return sum;
}

ceres::CostFunction* VisibilityCost::makeCostFunction(std::vector<Eigen::Vector3d> features_W,
                                                      const VisibilityOptions& options, int block_size) {
  constexpr int kStateBlock = core::kStateDim;
  constexpr int kKnotBlock = core::kStateDim + core::kInputDim;
  if (block_size != kStateBlock && block_size != kKnotBlock) {
    throw std::invalid_argument("VisibilityCost: block size " + std::to_string(block_size) + " is neither " +
                                std::to_string(kStateBlock) + " nor " + std::to_string(kKnotBlock));
  }
  auto functor = std::make_unique<VisibilityCost>(std::move(features_W), options);
  const int n = functor->numResiduals();
  if (n == 0) return nullptr;
  if (block_size == kStateBlock) {
    return new ceres::AutoDiffCostFunction<VisibilityCost, ceres::DYNAMIC, kStateBlock>(functor.release(), n);
  }
  return new ceres::AutoDiffCostFunction<VisibilityCost, ceres::DYNAMIC, kKnotBlock>(functor.release(), n);
}

}  // namespace aerobat::planning
