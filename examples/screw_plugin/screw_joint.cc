// acme.screw — an example joint plugin: a screw (helical) joint, the nut on a lead screw.
//
// Built as a MODULE library (see CMakeLists.txt next to this file) and loaded at run time:
//
//   orthodyn::JointRegistry registry;
//   registry.LoadPlugin("libacme_screw.so");
//   spec.type = "acme.screw"; spec.attributes["pitch"] = "0.0025";   // metres per turn
//   builder.AddJoint(registry.Create(spec));
//
// The joint connects a parent P (possibly the world) and a child C through joint frames Jp = X_P
// X_PJ and Jc = X_C X_CJ, with the screw axis along J's z. Write u_i = R_Jp e_i and w_i = R_Jc e_i
// for the frame axes in the world, d = o_Jc − o_Jp, and k = pitch / 2π (the lead per radian). Five
// rows:
//
//   Φ1 = u3·w1,  Φ2 = u3·w2           the child's axis stays parallel to the parent's,
//   Φ3 = u1·d,   Φ4 = u2·d            the child's origin stays on the parent's axis,
//   Φ5 = u3·d − k θ,  θ = atan2(u2·w1, u1·w1) + 2π n   the axial slide follows the rotation.
//
// Rows 1–4 are the cylindrical joint's rows about J's z, kept in orthodyn::FramedJoint's table of
// primitive rows; the slide s = u3·d and the two parts C = u1·w1, S = u2·w1 of the angle are
// primitives::BilinearRow too, with linear gradients and constant Hessians. θ is not polynomial:
// it is the angle of the point (C, S), and the chain rule through atan2 gives its derivatives (see
// Theta below).
//
// Continuity over turns: atan2 gives θ only modulo 2π, and its principal value jumps by 2π at ±π,
// which would pull the nut back by one pitch every half turn. The joint's position q = θ is
// declared an angle (IsAngle), so the model keeps the last step's θ in State::reference_positions
// (RATTLE updates it after every step, JointSpace::SetState sets it), and Φ5 takes the turn count n
// that puts θ nearest that reference (UnwrapAngle). The row is then continuous over any number of
// turns as long as θ moves by less than π per step; without a reference (a joint evaluated outside
// a model) θ is the principal value. The turn count is constant between references, so G, γ and
// the Hessian are those of the principal value. They are singular where C = S = 0, i.e. where the
// child's x axis is along the parent's z axis — far from the constraint manifold, where
// C² + S² = 1.

#include <fmt/format.h>
#include <orthodyn/core/joint.h>
#include <orthodyn/joints/framed_joint.h>
#include <orthodyn/joints/plugin.h>
#include <orthodyn/joints/primitives.h>

#include <cmath>
#include <memory>
#include <utility>

namespace acme {
namespace {

using orthodyn::JointInput;
using orthodyn::JointSpec;
using orthodyn::kBodyCoords;
using orthodyn::Mat34;
using orthodyn::Vec12;
using orthodyn::Vec3;
using orthodyn::primitives::BilinearRow;

constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr int kCoords = 2 * kBodyCoords;  // the joint's 24 coordinates (parent, child)
constexpr int kSlideRow = 4;              // Φ5, after the table's four rows

// ∂Φ/∂x of a BilinearRow into a 1 × 24 row (parent's 12, then child's 12), overwritten.
void CalcRowGradient(const BilinearRow& row, const JointInput& in, Eigen::Ref<Eigen::MatrixXd> g) {
  row.CalcJacobian(in.X(0), in.X(1), g.leftCols(kBodyCoords), g.rightCols(kBodyCoords));
}

// θ = atan2(S, C) and its derivatives, with S = u2·w1 and C = u1·w1 bilinear. With ρ² = S² + C²:
//   ∇θ = (C ∇S − S ∇C) / ρ²,
//   ∇²θ = (C ∇²S − S ∇²C) / ρ² + [−2SC ∇S∇Sᵀ + 2SC ∇C∇Cᵀ + (S² − C²)(∇S∇Cᵀ + ∇C∇Sᵀ)] / ρ⁴
// (second derivatives of atan2: θ_SS = −2SC/ρ⁴, θ_CC = 2SC/ρ⁴, θ_SC = (S² − C²)/ρ⁴), so that
//   ẋᵀ∇²θ ẋ = (C ẋᵀ∇²S ẋ − S ẋᵀ∇²C ẋ) / ρ² + [−2SC Ṡ² + 2SC Ċ² + 2(S² − C²) Ṡ Ċ] / ρ⁴
//           = (C ẋᵀ∇²S ẋ − S ẋᵀ∇²C ẋ) / ρ² − 2 θ̇ (S Ṡ + C Ċ) / ρ².
// A BilinearRow's γ is −ẋᵀ∇²f ẋ, hence the signs below.
class Theta {
 public:
  Theta() = default;
  Theta(const BilinearRow& S, const BilinearRow& C) : S_(S), C_(C) {}

  /// atan2(S, C) ∈ (−π, π].
  double Principal(const JointInput& in) const {
    return std::atan2(S_.Residual(in.X(0), in.X(1)), C_.Residual(in.X(0), in.X(1)));
  }

  /// g += scale ∇θ (g: 1 × 24).
  void AddGradient(const JointInput& in, double scale, Eigen::Ref<Eigen::MatrixXd> g) const {
    const Parts p = CalcParts(in);
    g += (scale / p.rho2) * (p.c * p.g.row(0) - p.s * p.g.row(1));
  }

  /// ẋᵀ∇²θ ẋ: θ̈ = ∇θ·ẍ + this.
  double Curvature(const JointInput& in) const {
    const Parts p = CalcParts(in);
    Eigen::Matrix<double, kCoords, 1> xdot;
    xdot << Eigen::Map<const Vec12>(in.xdot[0]), Eigen::Map<const Vec12>(in.xdot[1]);
    const double sdot = p.g.row(0).dot(xdot), cdot = p.g.row(1).dot(xdot);
    const double thetadot = (p.c * sdot - p.s * cdot) / p.rho2;
    const double S_curv = -S_.CalcGamma(in.Xdot(0), in.Xdot(1));
    const double C_curv = -C_.CalcGamma(in.Xdot(0), in.Xdot(1));
    return (p.c * S_curv - p.s * C_curv) / p.rho2 -
           2.0 * thetadot * (p.s * sdot + p.c * cdot) / p.rho2;
  }

  /// H += scale ∇²θ (H: 24 × 24).
  void AddHessian(const JointInput& in, double scale, Eigen::Ref<Eigen::MatrixXd> H) const {
    if (scale == 0.0) return;
    const Parts p = CalcParts(in);
    constexpr int n = kBodyCoords;
    const auto add_row = [&](const BilinearRow& row, double mu) {
      row.AddHessianContraction(mu, H.block(0, 0, n, n), H.block(0, n, n, n), H.block(n, 0, n, n),
                                H.block(n, n, n, n));
    };
    add_row(S_, scale * p.c / p.rho2);
    add_row(C_, -scale * p.s / p.rho2);
    const auto gS = p.g.row(0), gC = p.g.row(1);
    const double sc = p.s * p.c, f = scale / (p.rho2 * p.rho2);
    H.noalias() += (f * -2.0 * sc) * gS.transpose() * gS;
    H.noalias() += (f * 2.0 * sc) * gC.transpose() * gC;
    H.noalias() += (f * (p.s * p.s - p.c * p.c)) * (gS.transpose() * gC + gC.transpose() * gS);
  }

 private:
  struct Parts {
    double s, c, rho2;
    Eigen::Matrix<double, 2, kCoords> g;  // ∇S, ∇C
  };

  Parts CalcParts(const JointInput& in) const {
    Parts p;
    p.s = S_.Residual(in.X(0), in.X(1));
    p.c = C_.Residual(in.X(0), in.X(1));
    p.rho2 = p.s * p.s + p.c * p.c;
    CalcRowGradient(S_, in, p.g.block(0, 0, 1, kCoords));
    CalcRowGradient(C_, in, p.g.block(1, 0, 1, kCoords));
    return p;
  }

  BilinearRow S_, C_;
};

/// A screw joint: one degree of freedom, rotation θ about J's z axis coupled to the slide
/// (pitch / 2π) θ along it. Joint coordinate q = θ (nq = nv = 1, v = q̇), an angle continuous over
/// turns.
class ScrewJoint final : public orthodyn::FramedJoint {
 public:
  explicit ScrewJoint(JointSpec spec)
      : FramedJoint(std::move(spec), "acme.screw", AxisUse::kIgnored) {
    const Vec3 axis_in = this->spec().axis;
    if (!((axis_in - Vec3::UnitZ()).norm() <= 1e-12)) {
      ThrowSpecError(fmt::format(
          "the screw axis is the z axis of the joint frame J; orient X_PJ and X_CJ instead of "
          "setting 'axis' (got axis {} {} {})",
          axis_in.x(), axis_in.y(), axis_in.z()));
    }
    pitch_ = this->spec().DoubleAttribute("pitch");
    lead_ = pitch_ / kTwoPi;

    namespace primitives = orthodyn::primitives;
    const Vec3 ex = Vec3::UnitX(), ey = Vec3::UnitY(), ez = Vec3::UnitZ();
    // The cylindrical joint's rows about J's z (its perpendicular basis of e_z is e_x, e_y).
    AddRow(primitives::Dot1(ParentDirection(ez), ChildDirection(ex)));
    AddRow(primitives::Dot1(ParentDirection(ez), ChildDirection(ey)));
    AddRow(primitives::PointInPlane(ParentDirection(ex), p_PJ(), p_CJ()));
    AddRow(primitives::PointInPlane(ParentDirection(ey), p_PJ(), p_CJ()));
    slide_ = primitives::PointInPlane(ParentDirection(ez), p_PJ(), p_CJ());
    theta_ = Theta(primitives::Dot1(ParentDirection(ey), ChildDirection(ex)),
                   primitives::Dot1(ParentDirection(ex), ChildDirection(ex)));
  }

  std::string_view type_name() const override { return "acme.screw"; }
  int num_rows() const override { return kSlideRow + 1; }
  /// The screw row contains atan2: not a polynomial in x, so the Hessians are not constant.
  bool is_quadratic() const override { return false; }
  int num_positions() const override { return 1; }
  int num_velocities() const override { return 1; }
  bool IsAngle(int /*k*/) const override { return true; }

  double pitch() const { return pitch_; }

 private:
  // θ on the branch nearest the model's reference: continuous over turns (see the file comment).
  double ContinuousTheta(const JointInput& in) const {
    const double theta = theta_.Principal(in);
    if (in.reference_positions == nullptr || position_slot() < 0) return theta;
    return orthodyn::UnwrapAngle(theta, in.reference_positions[position_slot()]);
  }

  void DoCalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const override {
    FramedJoint::DoCalcResidual(in, phi.head(kSlideRow));
    phi[kSlideRow] = slide_.Residual(in.X(0), in.X(1)) - lead_ * ContinuousTheta(in);
  }

  void DoCalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const override {
    FramedJoint::DoCalcJacobian(in, G.topRows(kSlideRow));
    CalcRowGradient(slide_, in, G.block(kSlideRow, 0, 1, kCoords));
    theta_.AddGradient(in, -lead_, G.block(kSlideRow, 0, 1, kCoords));
  }

  // γ5 = −ẋᵀ∇²Φ5 ẋ = γ of the slide + k ẋᵀ∇²θ ẋ, which carries the atan2's velocity products.
  void DoCalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const override {
    FramedJoint::DoCalcGamma(in, gamma.head(kSlideRow));
    gamma[kSlideRow] = slide_.CalcGamma(in.Xdot(0), in.Xdot(1)) + lead_ * theta_.Curvature(in);
  }

  // Exact: the constant Hessians of the bilinear rows plus the analytic Hessian of θ.
  void DoAddHessianContraction(const JointInput& in, Eigen::Ref<const Eigen::VectorXd> mu,
                               Eigen::Ref<Eigen::MatrixXd> H) const override {
    FramedJoint::DoAddHessianContraction(in, mu.head(kSlideRow), H);
    constexpr int n = kBodyCoords;
    slide_.AddHessianContraction(mu[kSlideRow], H.block(0, 0, n, n), H.block(0, n, n, n),
                                 H.block(n, 0, n, n), H.block(n, n, n, n));
    theta_.AddHessian(in, -lead_ * mu[kSlideRow], H);
  }

  // Joint coordinates (the CONVENTIONS of orthodyn/core/joint.h): q = θ, v = q̇,
  // R_rel = Rot(e_z, q), p_rel = k q e_z. Joint::CalcPositions unwraps q (IsAngle).
  void DoCalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const override {
    q[0] = theta_.Principal(in);
  }

  void DoCalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const override {
    V.setZero();
    theta_.AddGradient(in, 1.0, V);
  }

  // v̇ = ∇θ·ẍ + ẋᵀ∇²θ ẋ.
  void DoCalcVelocityMapBias(const JointInput& in,
                             Eigen::Ref<Eigen::VectorXd> bias) const override {
    bias[0] = theta_.Curvature(in);
  }

  void DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const override {
    const double c = std::cos(q[0]), s = std::sin(q[0]);
    X_JpJc->setZero();
    (*X_JpJc)(0, 0) = c;
    (*X_JpJc)(0, 1) = -s;
    (*X_JpJc)(1, 0) = s;
    (*X_JpJc)(1, 1) = c;
    (*X_JpJc)(2, 2) = 1.0;
    (*X_JpJc)(2, 3) = lead_ * q[0];
  }

  void DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd>,
                              Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                              Vec3* pdot_rel) const override {
    *omega_rel = v[0] * Vec3::UnitZ();
    *pdot_rel = (lead_ * v[0]) * Vec3::UnitZ();
  }

  double pitch_ = 0.0;  // metres per turn
  double lead_ = 0.0;   // k = pitch / 2π, metres per radian
  BilinearRow slide_;   // s = u3·d; Φ5 = s − k θ
  Theta theta_;         // S = u2·w1, C = u1·w1
};

}  // namespace
}  // namespace acme

ORTHODYN_JOINT_PLUGIN(registry) {
  registry.Register("acme.screw", [](const orthodyn::JointSpec& spec) {
    return std::make_unique<acme::ScrewJoint>(spec);
  });
}
