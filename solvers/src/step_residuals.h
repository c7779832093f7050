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
  // The worst ratio |Φ_i| / f_i is found by cross-multiplication, with one division at the end:
  // a division per row every Newton iteration was a measurable part of a small robot's step.
  double worst_phi = 0.0, worst_floor = orth_floor;
  Eigen::Index worst = 0;
  const Eigen::Index n_orth = phi_orth.size();
  for (Eigen::Index i = 0; i < n_orth; ++i) {
    const double a = std::abs(phi_orth(i));
    if (std::isnan(a)) {
      *worst_row = static_cast<int>(i);
      return a;
    }
    if (a > worst_phi) {
      worst_phi = a;
      worst = i;
    }
  }
  for (Eigen::Index i = 0; i < phi_joint.size(); ++i) {
    const double a = std::abs(phi_joint(i));
    const double f = phi_floor(i);
    if (std::isnan(a)) {
      *worst_row = static_cast<int>(n_orth + i);
      return a;
    }
    if (a * worst_floor > worst_phi * f) {
      worst_phi = a;
      worst_floor = f;
      worst = n_orth + i;
    }
  }
  *worst_row = static_cast<int>(worst);
  return worst_phi / worst_floor;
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
