#pragma once

// Residual measures the integrators share (rattle.cc, generalized_alpha.cc, dopri5.cc). Private.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "orthodyn/core/state.h"
#include "orthodyn/core/types.h"

namespace orthodyn::internal {

inline double MaxAbs(const Eigen::Ref<const Eigen::VectorXd>& v) {
  return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff();
}

/// The worst row of a position residual in units of its round-off floor (rattle.h): the
/// orthonormality rows phi_orth with the floor orth_floor, then the joint rows phi_joint with
/// their floors phi_floor; `worst_row` gets its index in that order. A non-finite residual is
/// reported as the worst.
inline double ResidualInFloors(const Eigen::Ref<const Eigen::VectorXd>& phi_orth, double orth_floor,
                               const Eigen::Ref<const Eigen::VectorXd>& phi_joint,
                               const Eigen::Ref<const Eigen::VectorXd>& phi_floor, int* worst_row) {
  Eigen::Index row_orth = 0, row_joint = 0;
  const double orth = phi_orth.size() ? phi_orth.cwiseAbs().maxCoeff(&row_orth) / orth_floor : 0.0;
  const double joint =
      phi_joint.size() ? phi_joint.cwiseAbs().cwiseQuotient(phi_floor).maxCoeff(&row_joint) : 0.0;
  // NaN compares false: a non-finite residual is reported as the worst
  if (joint > orth || std::isnan(joint)) {
    *worst_row = static_cast<int>(phi_orth.size() + row_joint);
    return std::isnan(orth) ? orth : joint;
  }
  *worst_row = static_cast<int>(row_orth);
  return orth;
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
