#include "aerobat/control/lqr.hpp"

namespace aerobat::control {

LqrSolution<core::kStateDim, core::kInputDim> lqrGain(const StateMatrix& A, const InputMatrix& B, const StateMatrix& Q,
                                                      const Eigen::Matrix4d& R) {
  return solveLqr<core::kStateDim, core::kInputDim>(A, B, Q, R);
}

}  // namespace aerobat::control
