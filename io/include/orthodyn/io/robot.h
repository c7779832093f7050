#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "orthodyn/core/state.h"
#include "orthodyn/core/types.h"
#include "orthodyn/export.h"
#include "orthodyn/io/urdf_loader.h"
#include "orthodyn/solvers/integrator.h"
#include "orthodyn/solvers/integrator_stats.h"
#include "orthodyn/solvers/joint_reactions.h"
#include "orthodyn/solvers/rattle.h"

namespace orthodyn {

class JointRegistry;

/// The pose of a floating base: its root link's frame in the world. A rotation matrix, not a
/// quaternion: the engine's unknowns are R itself (DESIGN §1).
struct BasePose {
  Mat3 R = Mat3::Identity();  ///< world ← base rotation (proper: RᵀR = I, det R = 1)
  Vec3 p = Vec3::Zero();      ///< world position of the base frame's origin
};

/// The twist of a floating base, both parts in world axes: Ṙ = j(ω) R, ṗ = v.
struct BaseTwist {
  Vec3 omega = Vec3::Zero();
  Vec3 v = Vec3::Zero();
};

/// ω̇ and p̈ of the base, world axes (the time derivatives of BaseTwist).
struct BaseAcceleration {
  Vec3 omega_dot = Vec3::Zero();
  Vec3 v_dot = Vec3::Zero();
};

/// The energy balance of a run: E(t) − E₀ − W(t), where W is the work of the non-conservative
/// forces (joint dampers, efforts) integrated by the trapezoidal rule over the steps. For a
/// conservative robot W = 0 and the drift is RATTLE's round-off; with dampers it also carries the
/// O(h²) error of the quadrature.
struct EnergyBalance {
  bool conservative = true;  ///< no damper and no effort so far
  /// Tracked when RobotOptions::rattle.track_energy is set (off by default: it costs the
  /// element and effort power every step); otherwise all zero.
  double initial = 0.0;    ///< E₀ (kinetic + gravity), J
  double work = 0.0;       ///< W(t) so far, J (≤ 0 for dampers)
  double max_drift = 0.0;  ///< largest |E − E₀ − W| after a step, J
};

/// A link frame's velocity: the angular velocity ω and the velocity v of the frame's origin, both
/// in the axes VelocityFrame names (kWorldAxes: world-aligned, Pinocchio's LOCAL_WORLD_ALIGNED;
/// kBodyAxes: the link's own axes, Pinocchio's LOCAL).
struct SpatialVelocity {
  Vec3 omega = Vec3::Zero();
  Vec3 v = Vec3::Zero();
};

/// 6 × num_dofs(): rows (ω; v), angular first as in SpatialVelocity (Pinocchio puts linear first).
using Jacobian6 = Eigen::Matrix<double, 6, Eigen::Dynamic>;

struct RobotOptions {
  UrdfOptions urdf;
  /// The integrator, by name (IntegratorNames(): "rattle", ...); `rattle` configures RATTLE's
  /// Newton iteration, `step` every integrator's step policy (with step.rtol > 0 each Step(h)
  /// is an error-controlled Advance over h).
  std::string integrator = "rattle";
  RattleOptions rattle;
  IntegratorOptions step;
};

/// A URDF robot in joint space (DESIGN §7): q, v, τ and q̈ in the order of the URDF's movable joints
/// (joint_names(); mimic followers excluded), simulated in maximal coordinates underneath.
///
/// Fixed base: the root link is welded to the world. Floating base
/// (RobotOptions::urdf.floating_base and a root with mass): the root link's body is free; its pose
/// and twist come with SetState and ForwardDynamics as BasePose / BaseTwist and are not part of q
/// and v.
///
/// Step() advances by RATTLE with τ held over the step; URDF damping and joint springs are
/// compliant rows of its system (ForcePath::kCompliant), stable at any step however light the
/// link, so a step is one RATTLE step. It allocates nothing. Accelerations,
/// reactions and link poses are computed on request at the current state.
///
/// Joint-space queries (Pinocchio's crba, rnea, nonLinearEffects, computeGeneralizedGravity,
/// centerOfMass, getFrameVelocity, getFrameJacobian) are evaluated at the current state, the one
/// SetState or Step left, and are const; each has a form that writes into a caller's buffer
/// (resized only when its size differs), and MassMatrix, InverseDynamics and LinkJacobian in that
/// form allocate nothing once warmed up. Their generalized velocity u has num_dofs() entries:
/// with a fixed base u = v; with a floating base u = (ω, ṗ, v), the base twist in world axes as
/// BaseTwist defines it, so the mass matrix includes the base's 6 coordinates (as Pinocchio's nv
/// does; Pinocchio's base velocity is (linear, angular) in the base's axes instead). Its
/// derivative u̇ is (BaseAcceleration::omega_dot, v_dot, q̈), its effort (the moment about the
/// base frame's origin and the force on the base, world axes; τ). URDF joint damping is not part
/// of InverseDynamics, BiasTerm or GravityTerm, as in Pinocchio's rnea: with damping d the
/// motion obeys M u̇ + b = τ − d v.
///
/// How they are computed. Every body's world-aligned Jacobian at its origin comes from the tree
/// joints' own relative velocities (Joint::CalcRelativeVelocity, linear in v), propagated from
/// the root, mimic followers folded in by the URDF coupling; M = Σ_b J_bᵀ M6_b J_b with the body's
/// tangent inertia in body axes. The bias b(q, v) = −M u̇₀, with u̇₀ the engine's forward dynamics
/// under gravity alone (every other force element cancelled, τ = 0); the gravity term the same at
/// v = 0. This reuses the engine's general joint interface (plugin joints, the mimic coupling
/// rows) instead of a second, joint-type-specific Newton–Euler pass, and keeps InverseDynamics the
/// exact inverse of ForwardDynamics; it costs one factorization per state, cached with M and the
/// Jacobians until the state changes.
///
/// A Robot is not thread-safe, not even its const queries: they fill internal caches. Use one
/// Robot per thread.
///
/// @code
///   Robot robot = Robot::FromUrdfFile("ur5_robot.urdf");
///   robot.SetState(q0, Eigen::VectorXd::Zero(robot.num_velocities()));
///   for (int n = 0; n < 1000; ++n) robot.Step(1e-3, tau);
///   const Eigen::VectorXd q = robot.q();
///   const Mat34 X_WE = robot.LinkPose("ee_link");
///   const Eigen::VectorXd qdd = robot.ForwardDynamics(q, v, tau);
/// @endcode
class ORTHODYN_EXPORT Robot {
 public:
  /// @throws UrdfError as LoadUrdfFile (orthodyn/io/urdf_loader.h).
  static Robot FromUrdfFile(const std::filesystem::path& path, const RobotOptions& options = {});
  static Robot FromUrdfFile(const std::filesystem::path& path, const JointRegistry& registry,
                            const RobotOptions& options = {});
  /// Takes over a loaded robot. The state is q = 0, v = 0 (base at the identity, at rest).
  explicit Robot(UrdfModel urdf, RattleOptions rattle_options = {});
  /// The same with the integrator and step policy of `options` (options.urdf is not used).
  /// @throws std::invalid_argument for an unknown integrator name.
  Robot(UrdfModel urdf, const RobotOptions& options);

  Robot(Robot&&) noexcept;
  Robot& operator=(Robot&&) noexcept;
  ~Robot();

  const Model& model() const;
  const UrdfInfo& info() const;
  const std::vector<std::string>& joint_names() const;
  int num_positions() const;
  int num_velocities() const;
  /// True when the root link is a free body (BasePose / BaseTwist apply).
  bool floating_base() const;
  /// The size of the queries' generalized velocity u: num_velocities(), plus 6 with a floating
  /// base.
  int num_dofs() const;

  /// Sets the time t and the state from q, v (URDF order); for a floating base also the base's
  /// pose and twist (the overload without them keeps the base where it is).
  /// @throws StateError for a wrong size, a non-finite number or a rotation that is not proper.
  void SetState(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t = 0.0);
  void SetState(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const BasePose& base,
                const BaseTwist& base_twist, double t = 0.0);

  /// Advances by h with joint efforts τ (URDF order) held constant over the step: one step of
  /// the integrator, or with error control (RobotOptions::step.rtol > 0) as many as its
  /// tolerance needs.
  /// @throws std::invalid_argument for a τ of the wrong size; NumericalError as Integrator::Step.
  void Step(double h, const Eigen::VectorXd& tau);
  /// Advances by h without efforts (τ = 0).
  void Step(double h);

  double time() const;
  /// The current q and v (URDF order), read from the bodies by SetState and Step: no work and no
  /// allocation here.
  const Eigen::VectorXd& q() const;
  const Eigen::VectorXd& v() const;
  BasePose base_pose() const;
  BaseTwist base_twist() const;
  /// q̈ at the current state under the efforts of the last Step (none before the first).
  Eigen::VectorXd qdd() const;
  /// World pose X_WF = [R | p] of a URDF link's frame (merged links included).
  /// @throws std::out_of_range naming the link if the robot has no such link.
  Mat34 LinkPose(std::string_view link) const;
  /// The velocity of a link frame (merged links included) at the current state.
  /// @throws std::out_of_range as LinkPose.
  SpatialVelocity LinkVelocity(std::string_view link,
                               VelocityFrame frame = VelocityFrame::kWorldAxes) const;
  /// The link frame's Jacobian: LinkVelocity = J u (rows ω; v), for the axes `frame` names.
  /// A link welded to the world has J = 0.
  /// @throws std::out_of_range as LinkPose.
  Jacobian6 LinkJacobian(std::string_view link,
                         VelocityFrame frame = VelocityFrame::kWorldAxes) const;
  void LinkJacobian(std::string_view link, VelocityFrame frame, Jacobian6* J) const;

  /// The joint-space mass matrix M(q), num_dofs() square, symmetric positive definite.
  Eigen::MatrixXd MassMatrix() const;
  void MassMatrix(Eigen::MatrixXd* M) const;
  /// τ = M u̇ + b at the current (q, v), for the accelerations u̇ (num_dofs()); no damping.
  /// @throws std::invalid_argument for a u̇ of the wrong size or not finite.
  Eigen::VectorXd InverseDynamics(const Eigen::VectorXd& udot) const;
  void InverseDynamics(const Eigen::VectorXd& udot, Eigen::VectorXd* tau) const;
  /// b(q, v) = τ for u̇ = 0: gravity, Coriolis and centrifugal efforts (no damping).
  Eigen::VectorXd BiasTerm() const;
  void BiasTerm(Eigen::VectorXd* b) const;
  /// g(q) = b(q, 0): the efforts that hold the robot still against gravity.
  Eigen::VectorXd GravityTerm() const;
  void GravityTerm(Eigen::VectorXd* g) const;
  /// The mass of the whole robot: the simulated bodies and, with a fixed base, the links welded
  /// to the world (UrdfInfo::world_mass), as Pinocchio counts it.
  double mass() const;
  /// The centre of mass of the whole robot (see mass()) and its velocity, world.
  Vec3 CenterOfMass() const;
  Vec3 CenterOfMassVelocity() const;

  /// The wrench a joint exerts on its child link at the current state under the last efforts,
  /// world axes, about the child joint frame's origin (solvers/joint_reactions.h).
  /// @throws std::out_of_range naming the joint if it is not a joint of the model (a merged fixed
  ///   joint has no constraint; load with merge_fixed = false to see its wrench).
  JointReaction Reaction(std::string_view joint) const;

  /// q̈ for (q, v, τ) without touching the simulated state. Fixed base only.
  /// @throws std::logic_error on a floating-base robot; StateError as SetState.
  Eigen::VectorXd ForwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                  const Eigen::VectorXd& tau) const;
  /// q̈ and the base acceleration for a floating base; also accepted with a fixed base, where
  /// base_pose and base_twist are ignored and *base_acceleration is zero.
  Eigen::VectorXd ForwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                  const Eigen::VectorXd& tau, const BasePose& base,
                                  const BaseTwist& base_twist,
                                  BaseAcceleration* base_acceleration) const;
  /// The same into *qdd (resized only when its size differs): allocates nothing once warmed up.
  void ForwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                       const Eigen::VectorXd& tau, Eigen::VectorXd* qdd) const;
  void ForwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                       const Eigen::VectorXd& tau, const BasePose& base,
                       const BaseTwist& base_twist, BaseAcceleration* base_acceleration,
                       Eigen::VectorXd* qdd) const;

  const State& state() const;
  const IntegratorStats& stats() const;
  const EnergyBalance& energy() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace orthodyn
