#pragma once

#include <Eigen/Core>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

class Model;

/// The frame in which a body's angular velocity ω and linear velocity v are given.
enum class VelocityFrame {
  kWorldAxes,  ///< ω in world axes (Ṙ = j(ω) R), v = ȧ in world axes
  kBodyAxes,   ///< ω in body axes (Ṙ = R j(ω)), v in body axes (ȧ = R v)
};

/// What an integrator advances: time, x = vec(X) and ẋ = vec(Ẋ), 12 numbers per body, body b at
/// [12 b, 12 b + 12). X = [R | a]: R the body's rotation, a the world position of its frame origin.
///
/// @code
///   State s(model);
///   s.SetBody(BodyIndex(0), R0, a0, omega0, v0, VelocityFrame::kBodyAxes);
/// @endcode
struct ORTHODYN_EXPORT State {
  /// Every body at X = [I | 0] and at rest.
  explicit State(const Model& model);
  explicit State(int num_bodies);

  double t = 0.0;
  Eigen::VectorXd x;
  Eigen::VectorXd xdot;
  /// Every joint's positions at the last step (Model::num_joint_positions() entries, joint j's from
  /// Joint::position_slot()), or empty. The bodies fix a joint angle only modulo 2π; reading it
  /// nearest this reference keeps it continuous over turns. JointSpace::SetState sets it, the
  /// integrators update it after every step (UpdateReferencePositions), and a State built from a
  /// Model starts it at zero.
  Eigen::VectorXd reference_positions;

  int num_bodies() const { return static_cast<int>(x.size() / kBodyCoords); }
  Eigen::Map<Mat34> X(BodyIndex b) { return Eigen::Map<Mat34>(x.data() + kBodyCoords * b.value()); }
  Eigen::Map<const Mat34> X(BodyIndex b) const {
    return Eigen::Map<const Mat34>(x.data() + kBodyCoords * b.value());
  }
  Eigen::Map<Mat34> Xdot(BodyIndex b) {
    return Eigen::Map<Mat34>(xdot.data() + kBodyCoords * b.value());
  }
  Eigen::Map<const Mat34> Xdot(BodyIndex b) const {
    return Eigen::Map<const Mat34>(xdot.data() + kBodyCoords * b.value());
  }
  Mat3 R(BodyIndex b) const { return X(b).leftCols<3>(); }
  Vec3 a(BodyIndex b) const { return X(b).col(3); }
  /// Body angular velocity: j(ω) = the skew part of RᵀṘ.
  Vec3 AngularVelocityBody(BodyIndex b) const;
  /// World angular velocity R ω.
  Vec3 AngularVelocityWorld(BodyIndex b) const;

  /// Sets one body's pose and velocity.
  /// @throws StateError if R is not a proper rotation (RᵀR = I to 1e-9 and det R > 0: RᵀR = I alone
  ///   admits reflections) or any number is not finite.
  void SetBody(BodyIndex b, const Mat3& R, const Vec3& a, const Vec3& omega, const Vec3& v,
               VelocityFrame frame = VelocityFrame::kWorldAxes);
};

/// Reads every joint's positions from the bodies, each angle nearest its previous reference, into
/// state->reference_positions (sized to the model if it is empty). Integrators call it after each
/// step, when no angle can have moved by π since the last reference.
ORTHODYN_EXPORT void UpdateReferencePositions(const Model& model, State* state);

/// Checks that a state fits a model and can be simulated: sizes, finite numbers, every R a proper
/// rotation, every Ṙ tangent (RᵀṘ skew).
/// @throws StateError naming the body and what is wrong.
ORTHODYN_EXPORT void CheckState(const Model& model, const State& state);

}  // namespace orthodyn
