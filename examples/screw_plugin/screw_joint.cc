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
//   Φ1 = w3·u1,  Φ2 = w3·u2           the child's axis stays parallel to the parent's,
//   Φ3 = u1·d,   Φ4 = u2·d            the child's origin stays on the parent's axis,
//   Φ5 = u3·d − k θ,  θ = atan2(u2·w1, u1·w1)   the axial slide follows the rotation.
//
// Rows 1–4 and the slide s = u3·d are bilinear in x (each a sum of dot products of two vectors
// that are linear in x: X c for a constant 4-vector c), so their gradients are linear and their
// Hessians constant. θ is not polynomial: it is the angle of the point (C, S) = (u1·w1, u2·w1),
// and the chain rule through atan2 gives its derivatives (see Theta below).
//
// Range: atan2 returns the principal value, θ ∈ (−π, π]. At θ = ±π it jumps by 2π, so Φ5 jumps by
// one pitch: the row describes the nut only within half a turn either side of the reference
// (|θ| < π). Beyond that the constraint would pull the nut back by one pitch. Counting turns would
// need a state carried from step to step, which a Joint does not have (its evaluation is a pure,
// const function of x). θ's gradient is smooth across ±π; only the residual jumps. The derivatives
// are singular where C = S = 0, i.e. where the child's x axis is along the parent's z axis — far
// from the constraint manifold, where C² + S² = 1.

#include <fmt/format.h>
#include <orthodyn/core/error.h>
#include <orthodyn/core/joint.h>
#include <orthodyn/core/math.h>
#include <orthodyn/joints/plugin.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <memory>
#include <string>
#include <system_error>
#include <utility>

namespace acme {
namespace {

using orthodyn::JointInput;
using orthodyn::JointSpec;
using orthodyn::kBodyCoords;
using orthodyn::Mat3;
using orthodyn::Mat34;
using orthodyn::ModelError;
using orthodyn::Vec3;
using orthodyn::Vec4;

constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr int kParent = 0;
constexpr int kChild = 1;
constexpr int kCoords = 2 * kBodyCoords;  // the joint's 24 coordinates (parent, child)

using Gradient = Eigen::Matrix<double, 1, kCoords>;
using Hessian = Eigen::Matrix<double, kCoords, kCoords>;

// One term sign · (X_a c_a)·(X_b c_b) of a bilinear form on the two bodies' coordinates.
// y = X c is linear in vec(X): ∂y/∂vec(X) = cᵀ ⊗ I₃, so column 3i + r of body a's block of the
// gradient is c_a[i] (X_b c_b)[r].
struct Term {
  double sign = 1.0;
  int a = kParent;
  Vec4 c_a = Vec4::Zero();
  int b = kChild;
  Vec4 c_b = Vec4::Zero();
};

// f(x) = Σ terms; at most two terms per form here.
struct BilinearForm {
  int size = 0;
  Term terms[2];

  // f(x).
  double Value(const Mat34* X) const {
    double f = 0.0;
    for (int n = 0; n < size; ++n) {
      const Term& t = terms[n];
      f += t.sign * (X[t.a] * t.c_a).dot(X[t.b] * t.c_b);
    }
    return f;
  }
  // ḟ = ∇f · ẋ.
  double Rate(const Mat34* X, const Mat34* V) const {
    double f = 0.0;
    for (int n = 0; n < size; ++n) {
      const Term& t = terms[n];
      f += t.sign * ((V[t.a] * t.c_a).dot(X[t.b] * t.c_b) + (X[t.a] * t.c_a).dot(V[t.b] * t.c_b));
    }
    return f;
  }
  // ẋᵀ ∇²f ẋ = Σ sign · 2 (Ẋ_a c_a)·(Ẋ_b c_b): the part of f̈ that is not ∇f · ẍ.
  double Curvature(const Mat34* V) const {
    double f = 0.0;
    for (int n = 0; n < size; ++n) {
      const Term& t = terms[n];
      f += 2.0 * t.sign * (V[t.a] * t.c_a).dot(V[t.b] * t.c_b);
    }
    return f;
  }
  // g += scale · ∇f.
  void AddGradient(const Mat34* X, double scale, Gradient* g) const {
    for (int n = 0; n < size; ++n) {
      const Term& t = terms[n];
      const Vec3 y_a = X[t.a] * t.c_a, y_b = X[t.b] * t.c_b;
      for (int i = 0; i < 4; ++i) {
        g->segment<3>(kBodyCoords * t.a + 3 * i) += (scale * t.sign * t.c_a[i]) * y_b.transpose();
        g->segment<3>(kBodyCoords * t.b + 3 * i) += (scale * t.sign * t.c_b[i]) * y_a.transpose();
      }
    }
  }
  // H += scale · ∇²f (constant): the (a, b) block gets (c_a c_bᵀ) ⊗ I₃, the (b, a) block its
  // transpose; for a = b both land on the same block.
  template <typename Matrix>
  void AddHessian(double scale, Matrix& H) const {
    for (int n = 0; n < size; ++n) {
      const Term& t = terms[n];
      const Eigen::Matrix4d C = (scale * t.sign) * t.c_a * t.c_b.transpose();
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
          for (int r = 0; r < 3; ++r) {
            H(kBodyCoords * t.a + 3 * i + r, kBodyCoords * t.b + 3 * j + r) += C(i, j);
            H(kBodyCoords * t.b + 3 * j + r, kBodyCoords * t.a + 3 * i + r) += C(i, j);
          }
        }
      }
    }
  }
};

// θ = atan2(S, C) and its derivatives, with S = u2·w1 and C = u1·w1 bilinear. With ρ² = S² + C²:
//   ∇θ = (C ∇S − S ∇C) / ρ²,
//   ∇²θ = (C ∇²S − S ∇²C) / ρ² + [−2SC ∇S∇Sᵀ + 2SC ∇C∇Cᵀ + (S² − C²)(∇S∇Cᵀ + ∇C∇Sᵀ)] / ρ⁴
// (second derivatives of atan2: θ_SS = −2SC/ρ⁴, θ_CC = 2SC/ρ⁴, θ_SC = (S² − C²)/ρ⁴), so that
//   ẋᵀ∇²θ ẋ = (C ẋᵀ∇²S ẋ − S ẋᵀ∇²C ẋ) / ρ² + [−2SC Ṡ² + 2SC Ċ² + 2(S² − C²) Ṡ Ċ] / ρ⁴
//           = (C ẋᵀ∇²S ẋ − S ẋᵀ∇²C ẋ) / ρ² − 2 θ̇ (S Ṡ + C Ċ) / ρ².
struct Theta {
  const BilinearForm* S;
  const BilinearForm* C;

  double Value(const Mat34* X) const { return std::atan2(S->Value(X), C->Value(X)); }

  void AddGradient(const Mat34* X, double scale, Gradient* g) const {
    const double s = S->Value(X), c = C->Value(X);
    const double rho2 = s * s + c * c;
    S->AddGradient(X, scale * c / rho2, g);
    C->AddGradient(X, -scale * s / rho2, g);
  }

  double Curvature(const Mat34* X, const Mat34* V) const {
    const double s = S->Value(X), c = C->Value(X);
    const double rho2 = s * s + c * c;
    const double sdot = S->Rate(X, V), cdot = C->Rate(X, V);
    const double thetadot = (c * sdot - s * cdot) / rho2;
    return (c * S->Curvature(V) - s * C->Curvature(V)) / rho2 -
           2.0 * thetadot * (s * sdot + c * cdot) / rho2;
  }

  void AddHessian(const Mat34* X, double scale, Hessian* H) const {
    const double s = S->Value(X), c = C->Value(X);
    const double rho2 = s * s + c * c, rho4 = rho2 * rho2;
    Gradient gS = Gradient::Zero(), gC = Gradient::Zero();
    S->AddGradient(X, 1.0, &gS);
    C->AddGradient(X, 1.0, &gC);
    S->AddHessian(scale * c / rho2, *H);
    C->AddHessian(-scale * s / rho2, *H);
    const Hessian cross = gS.transpose() * gC + gC.transpose() * gS;
    *H += (scale / rho4) * (-2.0 * s * c * (gS.transpose() * gS) +
                            2.0 * s * c * (gC.transpose() * gC) + (s * s - c * c) * cross);
  }
};

// "pitch" as a finite double, or a ModelError naming the joint.
double ReadPitch(const JointSpec& spec, const std::string& where) {
  const auto it = spec.attributes.find("pitch");
  if (it == spec.attributes.end()) {
    throw ModelError(fmt::format(
        "{}: joint '{}' (acme.screw): attribute 'pitch' is missing; give the lead in metres per "
        "turn, e.g. pitch: 0.0025",
        where, spec.name));
  }
  const std::string& text = it->second;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  while (first < last && std::isspace(static_cast<unsigned char>(*first))) ++first;
  while (last > first && std::isspace(static_cast<unsigned char>(last[-1]))) --last;
  double pitch = 0.0;
  const auto [end, error] = std::from_chars(first, last, pitch);  // locale-independent
  if (first == last || error != std::errc() || end != last || !std::isfinite(pitch)) {
    throw ModelError(fmt::format(
        "{}: joint '{}' (acme.screw): attribute 'pitch' = '{}' is not a finite number (metres "
        "per turn, e.g. 0.0025)",
        where, spec.name, text));
  }
  return pitch;
}

/// A screw joint: one degree of freedom, rotation θ about J's z axis coupled to the slide
/// (pitch / 2π) θ along it. Joint coordinate q = θ (nq = nv = 1, v = q̇); valid for |θ| < π.
class ScrewJoint final : public orthodyn::Joint {
 public:
  explicit ScrewJoint(JointSpec spec) : Joint(std::move(spec)) {
    const JointSpec& s = this->spec();
    const std::string where = s.source.empty() ? "ScrewJoint()" : s.source;
    if (s.bodies.size() != 2) {
      throw ModelError(
          fmt::format("{}: joint '{}' (acme.screw): expected 2 bodies (parent, child), got {}",
                      where, s.name, s.bodies.size()));
    }
    for (const auto& [label, X] : {std::pair{"X_PJ", &s.X_PJ}, std::pair{"X_CJ", &s.X_CJ}}) {
      const Mat3 R = X->leftCols<3>();
      if (!X->allFinite() || orthodyn::OrthonormalityError(R) > 1e-9 || R.determinant() < 0.0) {
        throw ModelError(fmt::format(
            "{}: joint '{}' (acme.screw): {} must be a finite rigid transform (a proper rotation "
            "and a translation)",
            where, s.name, label));
      }
    }
    if (!((s.axis - Vec3::UnitZ()).norm() <= 1e-12)) {
      throw ModelError(fmt::format(
          "{}: joint '{}' (acme.screw): the screw axis is the z axis of the joint frame J; "
          "orient X_PJ and X_CJ instead of setting 'axis' (got axis {} {} {})",
          where, s.name, s.axis.x(), s.axis.y(), s.axis.z()));
    }
    pitch_ = ReadPitch(s, where);
    lead_ = pitch_ / kTwoPi;

    // 4-vectors c with X c = a frame axis (c = [R_J e_i; 0]) or a frame origin (c = [p_J; 1]).
    const auto axis = [](const Mat34& X_J, int i) {
      Vec4 c = Vec4::Zero();
      c.head<3>() = X_J.col(i);
      return c;
    };
    const Vec4 u1 = axis(s.X_PJ, 0), u2 = axis(s.X_PJ, 1), u3 = axis(s.X_PJ, 2);
    const Vec4 w1 = axis(s.X_CJ, 0), w3 = axis(s.X_CJ, 2);
    const Vec4 o_P = orthodyn::Homogeneous(s.X_PJ.col(3)),
               o_C = orthodyn::Homogeneous(s.X_CJ.col(3));
    // v·d = v·(X_C o_C) − v·(X_P o_P) for a parent vector v = X_P c_v.
    const auto along_d = [&](const Vec4& c_v) {
      BilinearForm f;
      f.size = 2;
      f.terms[0] = Term{1.0, kParent, c_v, kChild, o_C};
      f.terms[1] = Term{-1.0, kParent, c_v, kParent, o_P};
      return f;
    };
    const auto dot = [](const Vec4& c_p, const Vec4& c_c) {
      BilinearForm f;
      f.size = 1;
      f.terms[0] = Term{1.0, kParent, c_p, kChild, c_c};
      return f;
    };
    rows_[0] = dot(u1, w3);
    rows_[1] = dot(u2, w3);
    rows_[2] = along_d(u1);
    rows_[3] = along_d(u2);
    rows_[4] = along_d(u3);  // the slide s = u3·d; row 5 is s − k θ
    sin_ = dot(u2, w1);
    cos_ = dot(u1, w1);
  }

  std::string_view type_name() const override { return "acme.screw"; }
  int num_rows() const override { return 5; }
  /// The screw row contains atan2: not a polynomial in x, so the Hessians are not constant.
  bool is_quadratic() const override { return false; }
  int num_positions() const override { return 1; }
  int num_velocities() const override { return 1; }

  double pitch() const { return pitch_; }

 private:
  Theta theta() const { return Theta{&sin_, &cos_}; }

  static void Load(const JointInput& in, Mat34* X) {
    X[kParent] = in.X(kParent);
    X[kChild] = in.X(kChild);
  }
  static void LoadRates(const JointInput& in, Mat34* V) {
    V[kParent] = in.Xdot(kParent);
    V[kChild] = in.Xdot(kChild);
  }

  void DoCalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const override {
    Mat34 X[2];
    Load(in, X);
    for (int i = 0; i < 5; ++i) phi[i] = rows_[i].Value(X);
    phi[4] -= lead_ * theta().Value(X);
  }

  void DoCalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const override {
    Mat34 X[2];
    Load(in, X);
    for (int i = 0; i < 5; ++i) {
      Gradient g = Gradient::Zero();
      rows_[i].AddGradient(X, 1.0, &g);
      if (i == 4) theta().AddGradient(X, -lead_, &g);
      G.row(i) = g;
    }
  }

  // γ = −ẋᵀ∇²Φ ẋ (scleronomic): −2 (Ẋ_a c_a)·(Ẋ_b c_b) per bilinear term, and for the screw row
  // additionally + k ẋᵀ∇²θ ẋ, which carries the atan2's velocity-product terms.
  void DoCalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const override {
    Mat34 X[2], V[2];
    Load(in, X);
    LoadRates(in, V);
    for (int i = 0; i < 5; ++i) gamma[i] = -rows_[i].Curvature(V);
    gamma[4] += lead_ * theta().Curvature(X, V);
  }

  // Exact: constant Hessians of the bilinear rows plus the analytic Hessian of θ (see Theta).
  void DoAddHessianContraction(const JointInput& in, Eigen::Ref<const Eigen::VectorXd> mu,
                               Eigen::Ref<Eigen::MatrixXd> H) const override {
    Mat34 X[2];
    Load(in, X);
    Hessian sum = Hessian::Zero();
    for (int i = 0; i < 5; ++i) rows_[i].AddHessian(mu[i], sum);
    Hessian theta_part = Hessian::Zero();
    theta().AddHessian(X, -lead_ * mu[4], &theta_part);
    H += sum + theta_part;
  }

  // Joint coordinates (the CONVENTIONS of orthodyn/core/joint.h): q = θ, v = q̇,
  // R_rel = Rot(e_z, q), p_rel = k q e_z.
  void DoCalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const override {
    Mat34 X[2];
    Load(in, X);
    q[0] = theta().Value(X);
  }

  void DoCalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const override {
    Mat34 X[2];
    Load(in, X);
    Gradient g = Gradient::Zero();
    theta().AddGradient(X, 1.0, &g);
    V.row(0) = g;
  }

  // v̇ = ∇θ·ẍ + ẋᵀ∇²θ ẋ.
  void DoCalcVelocityMapBias(const JointInput& in,
                             Eigen::Ref<Eigen::VectorXd> bias) const override {
    Mat34 X[2], V[2];
    Load(in, X);
    LoadRates(in, V);
    bias[0] = theta().Curvature(X, V);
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
  BilinearForm rows_[5];
  BilinearForm sin_, cos_;  // S = u2·w1, C = u1·w1
};

}  // namespace
}  // namespace acme

ORTHODYN_JOINT_PLUGIN(registry) {
  registry.Register("acme.screw", [](const orthodyn::JointSpec& spec) {
    return std::make_unique<acme::ScrewJoint>(spec);
  });
}
