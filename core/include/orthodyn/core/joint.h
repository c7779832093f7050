#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "orthodyn/core/joint_spec.h"
#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

/// What a joint reads: time and the coordinates of its bodies, in the order of JointSpec::bodies.
/// The world is the constant body X = [I | 0] with Ẋ = 0.
struct JointInput {
  double t = 0.0;
  /// x[k]: the 12 numbers vec(X_k) = (r1, r2, r3, a) of the joint's k-th body.
  const double* const* x = nullptr;
  /// xdot[k]: vec(Ẋ_k); null during the position stage.
  const double* const* xdot = nullptr;
  /// The model's joint positions at the last step (State::reference_positions, indexed by
  /// Joint::position_slot()), or null. The bodies fix an angle only modulo 2π; CalcPositions
  /// returns the value nearest this reference, so that angles stay continuous over any number of
  /// turns. Couplings read other joints' positions through the same array.
  const double* reference_positions = nullptr;

  Eigen::Map<const Mat34> X(int k) const { return Eigen::Map<const Mat34>(x[k]); }
  Eigen::Map<const Mat34> Xdot(int k) const { return Eigen::Map<const Mat34>(xdot[k]); }
};

/// The extension point: a joint adds num_rows() algebraic constraints Φ(x, t) = 0 on the
/// coordinates of its bodies (12 per body, the world's ignored).
///
/// Public methods are non-virtual and check sizes; implementers override the Do* methods, which
/// write whole blocks. Evaluation is const and must be thread-safe.
class ORTHODYN_EXPORT Joint {
 public:
  virtual ~Joint();
  Joint(const Joint&) = delete;
  Joint& operator=(const Joint&) = delete;

  const std::string& name() const { return spec_.name; }
  const JointSpec& spec() const { return spec_; }
  /// The bodies this joint connects, in the order of JointInput::x.
  const std::vector<BodyIndex>& bodies() const { return spec_.bodies; }
  int num_bodies() const { return static_cast<int>(spec_.bodies.size()); }
  /// The registry key this joint was created under.
  virtual std::string_view type_name() const = 0;
  /// m, fixed for the instance.
  virtual int num_rows() const = 0;
  /// True when every row is a polynomial of degree ≤ 2 in x (constant Hessians).
  virtual bool is_quadratic() const { return false; }

  /// Φ(x, t), size m.
  void CalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const;
  /// G = ∂Φ/∂x, m × (12·nb); body k occupies columns [12k, 12k + 12). World blocks are written
  /// but ignored by the assembler.
  void CalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const;
  /// ν = −∂Φ/∂t, the right-hand side of G ẋ = ν (zero unless the joint is driven).
  void CalcNu(const JointInput& in, Eigen::Ref<Eigen::VectorXd> nu) const;
  /// γ, the right-hand side of G ẍ = γ: −ẋᵀ ∇²Φ ẋ for a scleronomic joint.
  void CalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const;
  /// H += Σₖ μₖ ∇²Φₖ, (12·nb) square.
  void AddHessianContraction(const JointInput& in, Eigen::Ref<const Eigen::VectorXd> mu,
                             Eigen::Ref<Eigen::MatrixXd> H) const;

  /// @name Joint coordinates
  // clang-format off
  /// CONVENTIONS (a contract between the built-in joints, the tree placement and the independent
  /// joint-space reference of the tests — the "convention table"):
  /// ## orthodyn joint-coordinate conventions (shared contract — follow exactly)
  ///
  /// Bodies: X = [R | a] (R rotation, a = world position of the body frame origin). World angular velocity ω
  /// with Ṙ = j(ω) R (j(w) v = w × v). A JointSpec has bodies = {parent, child} (parent may be the world,
  /// X = [I | 0]), X_PJ = [R_PJ | p_PJ] (joint frame J on the parent, in parent coordinates) and X_CJ = [R_CJ | p_CJ]
  /// (joint frame J on the child, in child coordinates), and `axis` (in J coordinates; normalized by the joint).
  ///
  /// Joint frames in the world: Jp: R_Jp = R_P R_PJ, o_Jp = R_P p_PJ + a_P. Jc: R_Jc = R_C R_CJ, o_Jc = R_C p_CJ + a_C.
  /// Relative pose of Jc in Jp: R_rel = R_Jpᵀ R_Jc, p_rel = R_Jpᵀ (o_Jc − o_Jp).
  /// Relative angular velocity in Jp axes: ω_rel = R_Jpᵀ (ω_C − ω_P); relative linear velocity ṗ_rel = d/dt p_rel (Jp axes).
  /// Rot(u, θ) = exp(θ j(u)) (right-handed rotation by θ about unit u). u = the joint's unit axis.
  ///
  /// | type | nq, nv | R_rel | p_rel | v |
  /// |---|---|---|---|---|
  /// | revolute (alias continuous) | 1, 1 | Rot(u, q) | 0 | q̇ |
  /// | prismatic | 1, 1 | I | q u | q̇ |
  /// | universal | 2, 2 | Rot(e_x, q1) Rot(e_y, q2) (e_x, e_y: J's x and y axes; `axis` ignored) | 0 | q̇ |
  /// | cylindrical | 2, 2 | Rot(u, q1) | q2 u | q̇ |
  /// | planar | 3, 3 | Rot(u, q3) | q1 e1 + q2 e2 | q̇ |
  /// | spherical | 3, 3 | exp(j(q)) (q = rotation vector, |q| < π) | 0 | ω_rel in Jc axes: R_relᵀ ω_rel |
  /// | weld (alias fixed) | 0, 0 | I | 0 | — |
  ///
  /// Planar in-plane basis: n = u; let k be the index of the smallest |n_k| (first on ties); e1 = normalize(e_k − (n·e_k) n); e2 = n × e1.
  /// A joint effort τ (size nv) is the generalized force conjugate to v (its power is τᵀ v). "Joint-space
  /// acceleration" means v̇ (= q̈ for every type except spherical).
  ///
  // clang-format on
  /// Joints that have them (revolute, prismatic, universal, ...) expose nq positions q and nv
  /// velocities v, with v = V(x) ẋ. v need not be q̇: a spherical joint's v is the relative angular
  /// velocity. Joints without coordinates (distance, point-on-line, couplings) keep nq = nv = 0.
  /// The relative pose and velocity describe the child joint frame Jc in the parent joint frame Jp
  /// (Jp = X_parent X_PJ, Jc = X_child X_CJ), so that a tree can be placed from (q, v).
  ///@{
  virtual int num_positions() const { return 0; }
  virtual int num_velocities() const { return 0; }
  /// True when position k is an angle that the bodies determine only modulo 2π (a revolute's q, a
  /// planar joint's q3). CalcPositions unwraps such a position to the value nearest the reference
  /// (JointInput::reference_positions), so it is continuous over turns.
  virtual bool IsAngle(int /*k*/) const { return false; }
  /// True when v = q̇ (revolute, prismatic, universal, ...); a spherical joint's v is an angular
  /// velocity, not the rate of its rotation vector. Couplings need it.
  virtual bool velocities_are_position_rates() const { return num_positions() == num_velocities(); }
  /// This joint's first entry in the model's array of joint positions (State::reference_positions),
  /// assigned by ModelBuilder::AddJoint; −1 before, or for a joint without positions.
  int position_slot() const { return position_slot_; }
  /// True when the joint places its child from its parent through CalcRelativePose and
  /// CalcRelativeVelocity, so that it can be a joint of the tree (the weld has no coordinates but
  /// does). Other joints close loops or couple coordinates.
  virtual bool defines_relative_pose() const { return num_velocities() > 0; }
  /// q read from the bodies' configurations, size nq; angles unwrapped to the value nearest
  /// in.reference_positions when that is set (and the joint belongs to a model).
  void CalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const;
  /// V = ∂v/∂ẋ, nv × (12·nb), at in.x. Its transpose maps a joint effort τ (nv) to the generalized
  /// forces Vᵀτ on the bodies (same power τᵀv on every admissible motion).
  void CalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const;
  /// V̇ ẋ, so that v̇ = V ẍ + V̇ ẋ; needs in.xdot.
  void CalcVelocityMapBias(const JointInput& in, Eigen::Ref<Eigen::VectorXd> bias) const;
  /// X_JpJc(q) = [R_rel | p_rel]: Jc in Jp.
  void CalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const;
  /// The angular velocity of Jc relative to Jp and the velocity ṗ_rel of Jc's origin as seen in Jp,
  /// both in Jp axes, for joint positions q and velocities v.
  void CalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd> q,
                            Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                            Vec3* pdot_rel) const;
  ///@}

 protected:
  explicit Joint(JointSpec spec);

  virtual void DoCalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const = 0;
  virtual void DoCalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const = 0;
  virtual void DoCalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const = 0;
  virtual void DoCalcNu(const JointInput& in, Eigen::Ref<Eigen::VectorXd> nu) const;
  /// The default forms it from central differences of the Jacobian (2 × 12 evaluations per
  /// moving body, accurate to about ε^(2/3) relative: enough for Newton's matrix, which is all the
  /// integrators use it for); a joint that has it in closed form should override this. It throws
  /// std::logic_error for a joint of more than 6 rows or 4 bodies, the most its differences are
  /// formed for without allocating.
  virtual void DoAddHessianContraction(const JointInput& in, Eigen::Ref<const Eigen::VectorXd> mu,
                                       Eigen::Ref<Eigen::MatrixXd> H) const;
  /// Joint-coordinate hooks; the defaults throw std::logic_error naming the joint, and are only
  /// called when num_velocities() > 0.
  virtual void DoCalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const;
  virtual void DoCalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const;
  virtual void DoCalcVelocityMapBias(const JointInput& in, Eigen::Ref<Eigen::VectorXd> bias) const;
  virtual void DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const;
  virtual void DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd> q,
                                      Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                                      Vec3* pdot_rel) const;

 private:
  friend class ModelBuilder;  // assigns position_slot_
  // Calls the joint-coordinate Do* hooks directly: it sizes every argument from the joint when it
  // is built (sizes are fixed per instance), so the public methods' checks would only repeat.
  friend class JointSpace;

  JointSpec spec_;
  int position_slot_ = -1;
};

/// The angle a + 2π k nearest the reference r (k an integer): how a joint angle read from the
/// bodies, which fix it only modulo 2π, is made continuous. Exact while the angle moved by less
/// than π since the reference was taken.
ORTHODYN_EXPORT double UnwrapAngle(double a, double reference);

}  // namespace orthodyn
