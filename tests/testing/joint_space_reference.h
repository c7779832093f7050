#pragma once

// An independent joint-space reference for the tests: a classical recursive multibody code in joint
// coordinates (Featherstone's spatial algebra, CRBA for the mass matrix, RNEA for the bias forces).
// It shares no code with orthodyn (it depends on Eigen only), so that the library's
// maximal-coordinate KKT results can be checked against it.
//
// clang-format off
// Joint coordinates follow orthodyn's convention table (core/include/orthodyn/core/joint.h):
//
//   Jp: R_Jp = R_P R_PJ, o_Jp = R_P p_PJ + a_P (the world has R_P = I, a_P = 0);
//   Jc: R_Jc = R_C R_CJ, o_Jc = R_C p_CJ + a_C;
//   R_rel = R_Jpᵀ R_Jc, p_rel = R_Jpᵀ (o_Jc − o_Jp), ω_rel = R_Jpᵀ (ω_C − ω_P), ṗ_rel = d/dt p_rel.
//   Rot(u, θ) = exp(θ j(u)), u = the joint's unit axis (the tree normalizes `axis`).
//
//   | type        | nq, nv | R_rel                     | p_rel         | v                              |
//   |-------------|--------|---------------------------|---------------|--------------------------------|
//   | revolute    | 1, 1   | Rot(u, q)                 | 0             | q̇                              |
//   | prismatic   | 1, 1   | I                         | q u           | q̇                              |
//   | universal   | 2, 2   | Rot(e_x, q1) Rot(e_y, q2) | 0             | q̇ (axis ignored)               |
//   | cylindrical | 2, 2   | Rot(u, q1)                | q2 u          | q̇                              |
//   | planar      | 3, 3   | Rot(u, q3)                | q1 e1 + q2 e2 | q̇                              |
//   | spherical   | 3, 3   | exp(j(q)), q rot. vector  | 0             | R_relᵀ ω_rel (Jc axes)         |
//   | weld        | 0, 0   | I                         | 0             | —                              |
//   | free        | 6, 6   | exp(j(q[3..5]))           | q[0..2]       | (R_relᵀ ω_rel, R_relᵀ ṗ_rel)   |
//
// kFree (floating joint) ordering, used for floating-base robots — positions first in q, but
// angular first in v:
//   q = (p_rel (3): position of Jc's origin in Jp coordinates,
//        φ (3): rotation vector of R_rel, R_rel = exp(j(φ)))
//   v = (ω (3): angular velocity of Jc relative to Jp, in Jc axes = R_relᵀ ω_rel,
//        ν (3): velocity of Jc's origin relative to Jp, in Jc axes = R_relᵀ ṗ_rel)
//   q̇ = (R_rel ν, J_r⁻¹(φ) ω). Its effort τ = (moment about Jc's origin (3), force (3)), both in
//   Jc axes (conjugate to v: power τᵀ v).
//
// Planar in-plane basis: n = u; k = index of the smallest |n_k| (first on ties);
// e1 = normalize(e_k − (n·e_k) n); e2 = n × e1.
// A joint effort τ (size nv) is the generalized force conjugate to v (power τᵀ v); "joint-space
// acceleration" is v̇. Gravity acts at every body's centre of mass. For spherical and free joints
// q̇ ≠ v: PositionDerivative() gives q̇(q, v), q̇ = J_r⁻¹(φ) ω for a rotation vector (valid for
// |φ| < 2π; J_r⁻¹ is singular at 2π).
// clang-format on

#include <Eigen/Core>
#include <vector>

namespace orthodyn::testing {

struct ReferenceJoint {
  enum class Type {
    kRevolute,
    kPrismatic,
    kUniversal,
    kSpherical,
    kCylindrical,
    kPlanar,
    kWeld,
    kFree
  };
  Type type = Type::kRevolute;
  int parent = -1;  // index of the parent body, -1 for the world (bodies are listed parents first)
  Eigen::Matrix3d R_PJ = Eigen::Matrix3d::Identity();  // joint frame on the parent (parent coords)
  Eigen::Vector3d p_PJ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_CJ = Eigen::Matrix3d::Identity();  // joint frame on the child (child coords)
  Eigen::Vector3d p_CJ = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // in J coordinates (normalized by the tree)
  double damping = 0.0;  // joint damper: generalized force −damping·v on each of its velocities
};

// com in body coordinates; inertia_G about the centre of mass, in body axes.
struct ReferenceBody {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_G = Eigen::Matrix3d::Zero();
};

// Number of positions / velocities of one joint type.
int ReferenceJointNq(ReferenceJoint::Type type);
int ReferenceJointNv(ReferenceJoint::Type type);

class ReferenceTree {
 public:
  // Body i's parent joint is joints[i]; joints[i].parent < i. Throws std::invalid_argument on a
  // malformed tree (size mismatch, bad parent index, zero axis where the axis is used).
  ReferenceTree(std::vector<ReferenceJoint> joints, std::vector<ReferenceBody> bodies,
                Eigen::Vector3d gravity);

  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  int nq() const { return nq_; }
  int nv() const { return nv_; }
  int position_offset(int joint) const;
  int velocity_offset(int joint) const;
  const std::vector<ReferenceJoint>& joints() const { return joints_; }  // axes normalized
  const std::vector<ReferenceBody>& bodies() const { return bodies_; }
  const Eigen::Vector3d& gravity() const { return gravity_; }

  // CRBA, nv × nv.
  Eigen::MatrixXd MassMatrix(const Eigen::VectorXd& q) const;
  // RNEA with v̇ = 0: Coriolis/centrifugal + gravity + damping (so M v̇ + Bias = τ).
  Eigen::VectorXd Bias(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;
  // RNEA: M v̇ + Coriolis/centrifugal + gravity, without the joint dampers (Pinocchio's rnea).
  Eigen::VectorXd InverseDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                  const Eigen::VectorXd& vdot) const;
  // M⁻¹ (τ − Bias), by an LDLT of M.
  Eigen::VectorXd Acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                               const Eigen::VectorXd& tau) const;

  // q̇ for the velocities v (q̇ = v except for spherical and free joints).
  Eigen::VectorXd PositionDerivative(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;

  // Forward kinematics: world rotation and world position of the body frame origin.
  void BodyPose(const Eigen::VectorXd& q, int body, Eigen::Matrix3d* R, Eigen::Vector3d* a) const;
  // World angular velocity and the (world) velocity of the body frame origin.
  void BodyVelocity(const Eigen::VectorXd& q, const Eigen::VectorXd& v, int body,
                    Eigen::Vector3d* omega_world, Eigen::Vector3d* adot) const;
  // 6 × nv, world-aligned: rows the world angular velocity and the world velocity of the body
  // frame's origin, per unit v.
  Eigen::MatrixXd BodyJacobian(const Eigen::VectorXd& q, int body) const;
  // True when every joint between the body and the world is a weld (the body cannot move).
  bool WeldedToWorld(int body) const;
  // Total mass, centre of mass and its velocity (world) of all bodies, or with moving_only of
  // those not welded to the world.
  void CenterOfMass(const Eigen::VectorXd& q, const Eigen::VectorXd& v, bool moving_only,
                    double* mass, Eigen::Vector3d* c, Eigen::Vector3d* cdot) const;
  double KineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;
  // −Σ m_i gᵀ (world position of COM i).
  double PotentialEnergy(const Eigen::VectorXd& q) const;

  // Mimic / linear coupling: the full velocities are v = C w, C (nv × nw), Ċ = 0. Returns ẇ from
  // (Cᵀ M C) ẇ = Cᵀ (τ_full − Bias(q, v_full)).
  Eigen::VectorXd ConstrainedAcceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& v_full,
                                          const Eigen::MatrixXd& C,
                                          const Eigen::VectorXd& tau_full) const;

 private:
  std::vector<ReferenceJoint> joints_;
  std::vector<ReferenceBody> bodies_;
  Eigen::Vector3d gravity_;
  std::vector<int> q_offset_;
  std::vector<int> v_offset_;
  int nq_ = 0;
  int nv_ = 0;
};

}  // namespace orthodyn::testing
