#pragma once
// The constraint residuals of a state, evaluated independently of any integrator's own account,
// and a check that an integrator keeps them at round-off after every step.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <limits>

#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/solvers/integrator.h"
#include "orthodyn/solvers/joint_inputs.h"
#include "orthodyn/solvers/kkt_structure.h"
#include "orthodyn/solvers/tangent_kkt_solver.h"

namespace orthodyn::testing {

/// max |Φ| over the orthonormality and joint rows, and max |G ẋ| over the same rows (for the
/// orthonormality rows, the entries of RᵀṘ + ṘᵀR).
struct ConstraintResidualsAt {
  double position = 0.0, velocity = 0.0;
};

inline ConstraintResidualsAt ConstraintResiduals(const Model& model, const State& s) {
  JointInputs inputs(model);
  inputs.Bind(s.x, &s.xdot, s.t, &s.reference_positions);
  Eigen::VectorXd phi_orth(kOrthonormalityRows * model.num_bodies());
  Eigen::VectorXd phi_joint(model.num_joint_rows());
  CalcOrthonormalityResiduals(s.x, phi_orth);
  CalcJointResiduals(model, inputs, phi_joint);
  TangentKktSolver kkt(model, MakeKktStructure(model));
  kkt.Factorize(s.x, inputs, s.t);
  Eigen::VectorXd g_xdot(model.num_joint_rows());
  kkt.MultiplyJointJacobian(s.xdot, g_xdot);
  ConstraintResidualsAt r;
  r.position = std::max(phi_orth.cwiseAbs().maxCoeff(), phi_joint.cwiseAbs().maxCoeff());
  r.velocity = g_xdot.cwiseAbs().maxCoeff();
  for (int b = 0; b < model.num_bodies(); ++b) {
    const Mat3 W = s.R(BodyIndex(b)).transpose() * s.Xdot(BodyIndex(b)).leftCols<3>();
    r.velocity = std::max(r.velocity, (W + W.transpose()).cwiseAbs().maxCoeff());
  }
  return r;
}

/// Steps `integrator` `steps` times by h from s and asserts after every step that the residuals
/// are within 1e-12 of the scale (max(1, |x|) and max(1, |ẋ|)): Newton or the projection stops at
/// a few round-off floors, ε (|G_i| |x| + max(1, |x|)) per row, a few times 1e-16 for scenes of
/// unit size, and |G ẋ| is left at the solve's round-off, cond · ε |ẋ|, so the bound leaves a
/// factor 100 on a condition number of 100. Prints the worst of each in ε; returns the last state.
inline State ExpectConstraintsHoldEveryStep(Integrator& integrator, const Model& model, State s,
                                            double h, int steps, const char* what) {
  constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
  double worst_position = 0.0, worst_velocity = 0.0;
  for (int n = 0; n < steps; ++n) {
    integrator.Step(&s, h);
    const ConstraintResidualsAt r = ConstraintResiduals(model, s);
    const double x_scale = std::max(1.0, s.x.cwiseAbs().maxCoeff());
    const double xdot_scale = std::max(1.0, s.xdot.cwiseAbs().maxCoeff());
    EXPECT_LE(r.position, 1e-12 * x_scale) << what << " at step " << n;
    EXPECT_LE(r.velocity, 1e-12 * xdot_scale) << what << " at step " << n;
    if (::testing::Test::HasFailure()) return s;
    worst_position = std::max(worst_position, r.position / x_scale);
    worst_velocity = std::max(worst_velocity, r.velocity / xdot_scale);
  }
  const IntegratorStats& stats = integrator.stats();
  std::printf(
      "%s: max |Phi| / scale = %.3g (%.1f eps), max |G xdot| / scale = %.3g (%.1f eps); "
      "iterations per step %.2f, factorizations per step %.2f\n",
      what, worst_position, worst_position / kEpsilon, worst_velocity, worst_velocity / kEpsilon,
      static_cast<double>(stats.newton_iterations) / static_cast<double>(stats.steps),
      static_cast<double>(stats.numeric_factorizations) / static_cast<double>(stats.steps));
  EXPECT_EQ(stats.steps, steps);
  EXPECT_EQ(stats.rejected_steps, 0);
  EXPECT_LE(stats.max_position_residual, 1e-12 * std::max(1.0, s.x.cwiseAbs().maxCoeff()));
  return s;
}

}  // namespace orthodyn::testing
