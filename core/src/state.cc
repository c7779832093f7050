#include "orthodyn/core/state.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <Eigen/LU>

#include "bound_joint_input.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"

namespace orthodyn {
namespace {

// A rotation read from a file or typed by a user carries a few digits; anything farther from
// orthonormal than this is a mistake, not round-off.
constexpr double kRotationTolerance = 1e-9;

std::string BodyLabel(const Model* model, BodyIndex b) {
  if (model != nullptr) return fmt::format("body '{}'", model->body(b).name());
  return fmt::format("body {}", b.value());
}

void CheckRotation(const Mat3& R, const std::string& label, const char* where) {
  if (!R.allFinite()) {
    throw StateError(fmt::format("{}: {}: rotation is not finite", where, label));
  }
  const double orth = OrthonormalityError(R);
  if (orth > kRotationTolerance) {
    throw StateError(fmt::format("{}: {}: R is not orthonormal (max |RᵀR - I| = {:.3g} > {:.0e})",
                                 where, label, orth, kRotationTolerance));
  }
  const double det = R.determinant();
  if (!(det > 0.0)) {
    throw StateError(
        fmt::format("{}: {}: R is a reflection, not a rotation (det R = {:.6g}; a proper rotation "
                    "has det R = +1)",
                    where, label, det));
  }
}

}  // namespace

State::State(int num_bodies)
    : x(Eigen::VectorXd::Zero(kBodyCoords * num_bodies)),
      xdot(Eigen::VectorXd::Zero(kBodyCoords * num_bodies)) {
  for (int b = 0; b < num_bodies; ++b) X(BodyIndex(b)).leftCols<3>().setIdentity();
}

State::State(const Model& model) : State(model.num_bodies()) {
  reference_positions = Eigen::VectorXd::Zero(model.num_joint_positions());
}

void UpdateReferencePositions(const Model& model, State* state) {
  if (state->reference_positions.size() != model.num_joint_positions()) {
    state->reference_positions = Eigen::VectorXd::Zero(model.num_joint_positions());
  }
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    if (joint.num_positions() == 0) continue;
    const internal::BoundInput bound(joint, *state);
    internal::JointVector q(joint.num_positions());
    joint.CalcPositions(bound.in, q);
    state->reference_positions.segment(joint.position_slot(), joint.num_positions()) = q;
  }
}

Vec3 State::AngularVelocityBody(BodyIndex b) const {
  return Vee(R(b).transpose() * Xdot(b).leftCols<3>());
}

Vec3 State::AngularVelocityWorld(BodyIndex b) const { return R(b) * AngularVelocityBody(b); }

void State::SetBody(BodyIndex b, const Mat3& R, const Vec3& a, const Vec3& omega, const Vec3& v,
                    VelocityFrame frame) {
  if (!b.is_valid() || b.value() >= num_bodies()) {
    throw StateError(fmt::format("State::SetBody(): body index {} out of range [0, {})", b.value(),
                                 num_bodies()));
  }
  const std::string label = BodyLabel(nullptr, b);
  CheckRotation(R, label, "State::SetBody()");
  if (!a.allFinite() || !omega.allFinite() || !v.allFinite()) {
    throw StateError(
        fmt::format("State::SetBody(): {}: position or velocity is not finite", label));
  }
  X(b).leftCols<3>() = R;
  X(b).col(3) = a;
  if (frame == VelocityFrame::kWorldAxes) {
    Xdot(b).leftCols<3>() = Skew(omega) * R;
    Xdot(b).col(3) = v;
  } else {
    Xdot(b).leftCols<3>() = R * Skew(omega);
    Xdot(b).col(3) = R * v;
  }
}

void CheckState(const Model& model, const State& state) {
  const Eigen::Index n = kBodyCoords * model.num_bodies();
  if (state.x.size() != n || state.xdot.size() != n) {
    throw StateError(fmt::format(
        "CheckState(): expected x and xdot of size {} (12 per body, {} bodies), got {} and {}", n,
        model.num_bodies(), state.x.size(), state.xdot.size()));
  }
  if (state.reference_positions.size() != 0 &&
      state.reference_positions.size() != model.num_joint_positions()) {
    throw StateError(fmt::format(
        "CheckState(): expected reference_positions of size {} (the model's joint positions) or "
        "empty, got {}",
        model.num_joint_positions(), state.reference_positions.size()));
  }
  if (!state.reference_positions.allFinite()) {
    throw StateError("CheckState(): reference_positions is not finite");
  }
  if (!std::isfinite(state.t)) throw StateError("CheckState(): time is not finite");
  for (int i = 0; i < model.num_bodies(); ++i) {
    const BodyIndex b(i);
    const std::string label = BodyLabel(&model, b);
    CheckRotation(state.R(b), label, "CheckState()");
    if (!state.X(b).allFinite() || !state.Xdot(b).allFinite()) {
      throw StateError(fmt::format("CheckState(): {}: position or velocity is not finite", label));
    }
    const Mat3 W = state.R(b).transpose() * state.Xdot(b).leftCols<3>();
    const double sym = (W + W.transpose()).cwiseAbs().maxCoeff();
    const double scale = 1.0 + W.cwiseAbs().maxCoeff();
    if (sym > kRotationTolerance * scale) {
      throw StateError(fmt::format(
          "CheckState(): {}: Ṙ is not tangent to the rotations (RᵀṘ must be skew; |RᵀṘ + ṘᵀR| = "
          "{:.3g})",
          label, sym));
    }
  }
}

}  // namespace orthodyn
