#pragma once

// Residual measures the integrators share (rattle.cc, generalized_alpha.cc). Private.

#include <Eigen/Core>
#include <algorithm>

#include "orthodyn/core/state.h"
#include "orthodyn/core/types.h"

namespace orthodyn::internal {

inline double MaxAbs(const Eigen::Ref<const Eigen::VectorXd>& v) {
  return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff();
}

/// max |RᵀṘ + ṘᵀR| over the bodies: the velocity residual of the orthonormality rows.
inline double OrthonormalityVelocityResidual(const State& state) {
  double worst = 0.0;
  for (int b = 0; b < state.num_bodies(); ++b) {
    const Mat3 W = state.R(BodyIndex(b)).transpose() * state.Xdot(BodyIndex(b)).leftCols<3>();
    worst = std::max(worst, (W + W.transpose()).cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace orthodyn::internal
