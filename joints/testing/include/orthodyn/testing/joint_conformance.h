#pragma once

// A finite-difference conformance suite for any Joint with two bodies (parent, child): the
// built-ins now, a plugin later. Header-only, so that any test executable can include it.
//
//   testing::ExpectJointConforms(factory, spec);                 // joint with coordinates
//   options.place_child = ...;                                    // joint without coordinates
//   testing::ExpectJointConforms(factory, spec, options);
//
// For each of two cases — the parent is the world (X = [I | 0], Ẋ = 0), or the parent is a body in
// a random rigid motion — and each of `num_samples` random samples, the child is put ON the
// constraint manifold with an admissible velocity: through CalcRelativePose / CalcRelativeVelocity
// at random (q, v) for joints with coordinates (and for nq = 0 joints such as weld that still
// define them), or by options.place_child. Then:
//
//   phi            Φ(x, t) = 0
//   G_xdot         G ẋ = ν
//   G_fd           G against central differences of Φ, column by column
//   gamma_fd       γ against −d²/dε² Φ(x + εẋ, t + ε) (central second difference; = −ẋᵀ∇²Φẋ when
//                  scleronomic)
//   nu_fd          ν against −∂Φ/∂t (central difference)
//   hessian_fd     H = Σ μₖ ∇²Φₖ (random μ) against central differences of Gᵀμ, column by column
//   hessian_sym    H symmetric
//   hessian_adds   AddHessianContraction adds to what H holds instead of overwriting it
//   rank           the rows are independent on the bodies' rigid motions: σ_min/σ_max of G T ≥ 1e-8
//                  (T: the tangent map (ω, v) ↦ ẋ of the moving bodies)
//   if is_quadratic():
//   gamma_hessian  γ = −ẋᵀ H(eₖ) ẋ row by row (exact for a quadratic joint)
//   hessian_const  H the same at another x
//   if the joint has coordinates (nv > 0):
//   positions      CalcPositions(x) returns the q used to place the child
//   velocity_map   V ẋ = v
//   bias_fd_V      bias against d/dt V(x(t)) · ẋ by central differences along a trajectory
//   bias_traj      bias against v̇ − V ẍ along a trajectory with acceleration: the parent spins up
//                  and accelerates, the child is placed with q(t) = q0 + q1 t + ½ q2 t² and
//                  v(t) = options.velocity_from_qdot(q(t), q̇(t)) (default v = q̇), and v̇, ẍ are
//                  central differences in t of the exact v(t), ẋ(t)
// and, unless options.off_manifold is false, G_fd, gamma_fd and hessian_fd once more at a point
// moved off the manifold (x + 0.1·random), since the derivative identities hold at every x and a
// formula that is right only where Φ = 0 or RᵀR = I is wrong.
//
// Only the columns of moving bodies are compared: the world's blocks are ignored by the assembler.
//
// TOLERANCES follow from the difference steps, not from observed errors. With u = machine epsilon
// and s = 1 + max(|x|∞, |ẋ|∞) of the sample (everything a sample computes scales with s):
//   δ = K u s², K = 64     rounding error of one evaluation of Φ (each entry is a sum of at most a
//                          few dozen products of numbers ≤ s, each rounded at u; K counts them
//                          generously); G, V, ... are one power of s lower, which δ also covers;
//   M = K s⁴               bound on the 3rd and 4th derivatives along the directions used (unit
//                          coordinate steps, or ẋ with |ẋ| ≤ s). It is 0 for the quadratic
//                          built-ins, whose differences are truncation-free, and a margin for other
//                          joints.
//   first central difference, step h:   |D f − f'|  ≤ M h²/6 + δ/h      (truncation + cancellation)
//   second central difference, step ε:  |D² f − f''| ≤ M ε²/12 + 4δ/ε²
// with h = 1e-5 (in x and in t) and ε = 2e-4 (near the optimum (48δ/M)^¼ of the second difference).
// Differences of Gᵀμ are scaled by |μ|₁; differences along a trajectory by 1 + |V|∞ (V multiplies
// the differenced ẍ). Direct identities (no difference) get δ times the powers of s of the factors:
// phi, positions δ; G_xdot, velocity_map δ s; gamma_hessian δ s²; hessian_sym, hessian_const δ;
// hessian_adds δ (1 + |B|∞) for the preset B.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "orthodyn/core/joint.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/types.h"

namespace orthodyn::testing {

/// Makes the joint under test from a spec (a registry factory, or a lambda calling a constructor).
using JointMaker = std::function<std::unique_ptr<Joint>(const JointSpec&)>;

/// Puts the child of a joint on its constraint manifold with an admissible velocity, given the
/// parent's X_P, Ẋ_P (the world's [I | 0], 0, or a body in rigid motion). For joints without
/// coordinates.
using ChildPlacer = std::function<void(const Joint& joint, std::mt19937& rng, const Mat34& X_P,
                                       const Mat34& Xdot_P, Mat34* X_C, Mat34* Xdot_C)>;

/// v(q, q̇) for a joint whose v is not q̇ (spherical: v = J_r(q) q̇).
using VelocityFromRate =
    std::function<Eigen::VectorXd(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot)>;

struct JointConformanceOptions {
  int num_samples = 8;         ///< per case (world parent, body parent)
  std::uint32_t seed = 20240;  ///< fixed, so that failures repeat
  double q_range = 1.5;  ///< q uniform in [−q_range, q_range]ⁿ: inside (−π, π) per entry
  double v_range = 1.5;  ///< v uniform in [−v_range, v_range]ⁿ
  VelocityFromRate velocity_from_qdot;  ///< empty: v = q̇ (needs nq = nv)
  ChildPlacer place_child;              ///< empty: place through the joint's coordinates
  bool world_parent = true;             ///< run the case bodies = {kWorld, 0}
  bool body_parent = true;              ///< run the case bodies = {0, 1}
  bool off_manifold = true;             ///< repeat the derivative checks away from the manifold
};

/// The worst error/tolerance ratio of each check (≤ 1 passes) and where it happened.
struct JointConformanceReport {
  struct Check {
    double worst_ratio = 0.0;
    int evaluations = 0;
    std::string worst;  ///< "body parent, sample 3: error 1e-9, tolerance 2e-8"
  };
  std::map<std::string, Check> checks;
  std::vector<std::string> exceptions;  ///< what a sample threw, if anything

  void Record(const std::string& name, double error, double tolerance, const std::string& where) {
    Check& check = checks[name];
    ++check.evaluations;
    const double ratio =
        std::isfinite(error) ? error / tolerance : std::numeric_limits<double>::infinity();
    if (ratio >= check.worst_ratio || check.evaluations == 1) {
      check.worst_ratio = ratio;
      std::ostringstream text;
      text << where << ": error " << error << ", tolerance " << tolerance;
      check.worst = text.str();
    }
  }
  bool passed() const {
    if (!exceptions.empty()) return false;
    for (const auto& entry : checks) {
      if (!(entry.second.worst_ratio <= 1.0)) return false;
    }
    return true;
  }
  bool Failed(const std::string& name) const {
    const auto it = checks.find(name);
    return it != checks.end() && !(it->second.worst_ratio <= 1.0);
  }
  std::string Summary() const {
    std::ostringstream text;
    for (const auto& [name, check] : checks) {
      text << "  " << name << ": worst error/tolerance " << check.worst_ratio << " over "
           << check.evaluations << " (" << check.worst << ")\n";
    }
    for (const std::string& e : exceptions) text << "  exception: " << e << "\n";
    return text.str();
  }
};

namespace conformance_internal {

using Vec24 = Eigen::Matrix<double, 2 * kBodyCoords, 1>;

// A JointInput over stacked (parent, child) coordinates; not copyable (it points into itself).
class PairInput {
 public:
  PairInput(const Vec24& x, const Vec24* xdot, double t) {
    x_[0] = x.data();
    x_[1] = x.data() + kBodyCoords;
    if (xdot != nullptr) {
      xdot_[0] = xdot->data();
      xdot_[1] = xdot->data() + kBodyCoords;
    }
    in_.t = t;
    in_.x = x_;
    in_.xdot = xdot != nullptr ? xdot_ : nullptr;
  }
  PairInput(const PairInput&) = delete;
  PairInput& operator=(const PairInput&) = delete;
  const JointInput& get() const { return in_; }

 private:
  const double* x_[2] = {nullptr, nullptr};
  const double* xdot_[2] = {nullptr, nullptr};
  JointInput in_;
};

inline Eigen::VectorXd Phi(const Joint& joint, const Vec24& x, double t) {
  Eigen::VectorXd phi(joint.num_rows());
  joint.CalcResidual(PairInput(x, nullptr, t).get(), phi);
  return phi;
}
inline Eigen::MatrixXd Jacobian(const Joint& joint, const Vec24& x, double t) {
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(joint.num_rows(), 2 * kBodyCoords);
  joint.CalcJacobian(PairInput(x, nullptr, t).get(), G);
  return G;
}
inline Eigen::VectorXd Nu(const Joint& joint, const Vec24& x, double t) {
  Eigen::VectorXd nu(joint.num_rows());
  joint.CalcNu(PairInput(x, nullptr, t).get(), nu);
  return nu;
}
inline Eigen::VectorXd Gamma(const Joint& joint, const Vec24& x, const Vec24& xdot, double t) {
  Eigen::VectorXd gamma(joint.num_rows());
  joint.CalcGamma(PairInput(x, &xdot, t).get(), gamma);
  return gamma;
}
inline Eigen::MatrixXd Hessian(const Joint& joint, const Vec24& x, const Eigen::VectorXd& mu,
                               double t) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2 * kBodyCoords, 2 * kBodyCoords);
  joint.AddHessianContraction(PairInput(x, nullptr, t).get(), mu, H);
  return H;
}
inline Eigen::MatrixXd VelocityMap(const Joint& joint, const Vec24& x, double t) {
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(joint.num_velocities(), 2 * kBodyCoords);
  joint.CalcVelocityMap(PairInput(x, nullptr, t).get(), V);
  return V;
}

inline Mat3 RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return ExpSkew(Vec3(normal(rng), normal(rng), normal(rng)));
}
inline Eigen::VectorXd RandomUniform(std::mt19937& rng, int n, double range) {
  std::uniform_real_distribution<double> uniform(-range, range);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = uniform(rng);
  return v;
}
inline Vec3 RandomVec3(std::mt19937& rng, double range) { return RandomUniform(rng, 3, range); }

inline double MaxAbs(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  return A.size() == 0 ? 0.0 : A.cwiseAbs().maxCoeff();
}

// The tangent map of one body: ẋ = T (ω, v) for Ṙ = j(ω) R, ȧ = v (world axes).
inline Eigen::Matrix<double, kBodyCoords, 6> TangentMap(const Mat34& X) {
  Eigen::Matrix<double, kBodyCoords, 6> T = Eigen::Matrix<double, kBodyCoords, 6>::Zero();
  for (int k = 0; k < 3; ++k) T.block<3, 3>(3 * k, 0) = -Skew(X.col(k));  // ω × r_k = −r_k × ω
  T.block<3, 3>(9, 3).setIdentity();
  return T;
}

}  // namespace conformance_internal

/// Places the child so that Jc sits at CalcRelativePose(q) in Jp and moves relative to it with
/// CalcRelativeVelocity(q, v), the parent being at X_P with velocity Ẋ_P (a rigid motion:
/// Ṙ_P = j(ω_P) R_P). The inverse of what CalcPositions and the velocity map read.
inline void PlaceChildFromCoordinates(const Joint& joint, const Mat34& X_P, const Mat34& Xdot_P,
                                      const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                      Mat34* X_C, Mat34* Xdot_C) {
  const Mat3 R_PJ = joint.spec().X_PJ.leftCols<3>(), R_CJ = joint.spec().X_CJ.leftCols<3>();
  const Vec3 p_PJ = joint.spec().X_PJ.col(3), p_CJ = joint.spec().X_CJ.col(3);
  Mat34 X_rel;
  joint.CalcRelativePose(q, &X_rel);
  Vec3 omega_rel, pdot_rel;
  joint.CalcRelativeVelocity(q, v, &omega_rel, &pdot_rel);

  const Mat3 R_P = X_P.leftCols<3>(), Rdot_P = Xdot_P.leftCols<3>();
  const Vec3 omega_P = Vee(Rdot_P * R_P.transpose());
  // Jp and its motion.
  const Mat3 R_Jp = R_P * R_PJ, Rdot_Jp = Rdot_P * R_PJ;
  const Vec3 o_Jp = R_P * p_PJ + X_P.col(3), odot_Jp = Rdot_P * p_PJ + Xdot_P.col(3);
  // Jc = Jp · X_rel, differentiated: ω_C = ω_P + R_Jp ω_rel, ȯ_Jc = ȯ_Jp + Ṙ_Jp p_rel + R_Jp ṗ_rel.
  const Mat3 R_Jc = R_Jp * X_rel.leftCols<3>();
  const Vec3 o_Jc = o_Jp + R_Jp * X_rel.col(3);
  const Vec3 omega_C = omega_P + R_Jp * omega_rel;
  const Vec3 odot_Jc = odot_Jp + Rdot_Jp * X_rel.col(3) + R_Jp * pdot_rel;
  // The child body from its joint frame.
  const Mat3 R_C = R_Jc * R_CJ.transpose();
  const Mat3 Rdot_C = Skew(omega_C) * R_C;
  X_C->leftCols<3>() = R_C;
  X_C->col(3) = o_Jc - R_C * p_CJ;
  Xdot_C->leftCols<3>() = Rdot_C;
  Xdot_C->col(3) = odot_Jc - Rdot_C * p_CJ;
}

/// Runs the checks above and returns the worst ratios, without asserting anything (so that the
/// suite itself can be tested on joints with planted errors).
inline JointConformanceReport CheckJointConformance(const JointMaker& make, JointSpec spec,
                                                    const JointConformanceOptions& options = {}) {
  using conformance_internal::Vec24;
  namespace ci = conformance_internal;
  constexpr int n = 2 * kBodyCoords;
  constexpr double u = std::numeric_limits<double>::epsilon();
  constexpr double K = 64.0;
  constexpr double h = 1e-5;    // first differences, in x and in t
  constexpr double eps = 2e-4;  // second differences

  JointConformanceReport report;
  std::mt19937 rng(options.seed);

  for (int parent_case = 0; parent_case < 2; ++parent_case) {
    const bool world = parent_case == 0;
    if (world ? !options.world_parent : !options.body_parent) continue;
    spec.bodies = world ? std::vector<BodyIndex>{kWorld, BodyIndex(0)}
                        : std::vector<BodyIndex>{BodyIndex(0), BodyIndex(1)};
    std::unique_ptr<Joint> joint;
    try {
      joint = make(spec);
    } catch (const std::exception& e) {
      report.exceptions.push_back(std::string("factory: ") + e.what());
      continue;
    }
    const int m = joint->num_rows(), nq = joint->num_positions(), nv = joint->num_velocities();
    const int first = world ? kBodyCoords : 0;  // first column of a moving body
    const int nfree = n - first;

    for (int sample = 0; sample < options.num_samples; ++sample) {
      std::ostringstream where_text;
      where_text << joint->type_name() << " '" << joint->name() << "', "
                 << (world ? "world parent" : "body parent") << ", sample " << sample;
      const std::string where = where_text.str();
      try {
        // --- the parent, and its trajectory through t = 0 (used by the bias checks) ---
        // R_P(t) = exp(j((t + ½ c t²) w)) R0: ω_P(t) = (1 + c t) w, exact; a_P(t) quadratic.
        Mat3 R0 = Mat3::Identity();
        Vec3 w = Vec3::Zero(), a0 = Vec3::Zero(), a1 = Vec3::Zero(), a2 = Vec3::Zero();
        double c = 0.0;
        if (!world) {
          R0 = ci::RandomRotation(rng);
          w = ci::RandomVec3(rng, 1.0);
          c = ci::RandomUniform(rng, 1, 1.0)(0);
          a0 = ci::RandomVec3(rng, 1.0);
          a1 = ci::RandomVec3(rng, 1.0);
          a2 = ci::RandomVec3(rng, 1.0);
        }
        auto parent_at = [&](double t, Mat34* X_P, Mat34* Xdot_P) {
          const Mat3 R = ExpSkew((t + 0.5 * c * t * t) * w) * R0;
          X_P->leftCols<3>() = R;
          X_P->col(3) = a0 + a1 * t + 0.5 * a2 * t * t;
          Xdot_P->leftCols<3>() = Skew((1.0 + c * t) * w) * R;
          Xdot_P->col(3) = a1 + a2 * t;
        };

        // --- the child, on the manifold ---
        const bool by_coordinates = !options.place_child;
        Eigen::VectorXd q0 = ci::RandomUniform(rng, nq, options.q_range);
        Eigen::VectorXd q1 = ci::RandomUniform(rng, nq, options.v_range);
        Eigen::VectorXd q2 = ci::RandomUniform(rng, nq, options.v_range);
        auto velocity_of = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
          if (options.velocity_from_qdot) return options.velocity_from_qdot(q, qdot);
          if (nq != nv) throw std::invalid_argument("nq != nv: set velocity_from_qdot");
          return qdot;
        };
        auto state_at = [&](double t, Vec24* x, Vec24* xdot, Eigen::VectorXd* v) {
          Mat34 X_P, Xdot_P, X_C, Xdot_C;
          parent_at(t, &X_P, &Xdot_P);
          const Eigen::VectorXd q = q0 + q1 * t + 0.5 * q2 * t * t;
          *v = velocity_of(q, q1 + q2 * t);
          PlaceChildFromCoordinates(*joint, X_P, Xdot_P, q, *v, &X_C, &Xdot_C);
          x->head<kBodyCoords>() = Eigen::Map<const Vec12>(X_P.data());
          x->tail<kBodyCoords>() = Eigen::Map<const Vec12>(X_C.data());
          xdot->head<kBodyCoords>() = Eigen::Map<const Vec12>(Xdot_P.data());
          xdot->tail<kBodyCoords>() = Eigen::Map<const Vec12>(Xdot_C.data());
        };

        Vec24 x, xdot;
        Eigen::VectorXd v;
        const double t0 = 0.0;
        if (by_coordinates) {
          state_at(t0, &x, &xdot, &v);
        } else {
          Mat34 X_P, Xdot_P, X_C, Xdot_C;
          parent_at(t0, &X_P, &Xdot_P);
          options.place_child(*joint, rng, X_P, Xdot_P, &X_C, &Xdot_C);
          x << Eigen::Map<const Vec12>(X_P.data()), Eigen::Map<const Vec12>(X_C.data());
          xdot << Eigen::Map<const Vec12>(Xdot_P.data()), Eigen::Map<const Vec12>(Xdot_C.data());
        }
        const double s = 1.0 + std::max(ci::MaxAbs(x), ci::MaxAbs(xdot));
        const double delta = K * u * s * s;
        const double M = K * s * s * s * s;
        const double tol_first = M * h * h / 6.0 + delta / h;
        const double tol_second = M * eps * eps / 12.0 + 4.0 * delta / (eps * eps);

        // --- on the manifold ---
        report.Record("phi", ci::MaxAbs(ci::Phi(*joint, x, t0)), delta, where);
        const Eigen::MatrixXd G = ci::Jacobian(*joint, x, t0);
        const Eigen::VectorXd nu = ci::Nu(*joint, x, t0);
        report.Record("G_xdot", ci::MaxAbs(G.rightCols(nfree) * xdot.tail(nfree) - nu), delta * s,
                      where);

        // rank on the rigid motions of the moving bodies
        if (m > 0) {
          Eigen::MatrixXd T = Eigen::MatrixXd::Zero(nfree, nfree / 2);
          for (int b = world ? 1 : 0, k = 0; b < 2; ++b, ++k) {
            T.block(kBodyCoords * k, 6 * k, kBodyCoords, 6) =
                ci::TangentMap(Eigen::Map<const Mat34>(x.data() + kBodyCoords * b));
          }
          const Eigen::VectorXd sigma =
              Eigen::JacobiSVD<Eigen::MatrixXd>(G.rightCols(nfree) * T).singularValues();
          const double ratio = sigma(0) > 0.0 ? sigma(sigma.size() - 1) / sigma(0) : 0.0;
          // A rank decision, not an accuracy: 1e-8 is 1e7 u above the noise floor of σ and far
          // below the σ ratios of a well-posed joint at random configurations. More rows than
          // the bodies have rigid motions cannot be independent.
          const bool enough = m <= sigma.size();
          report.Record(
              "rank",
              enough && ratio > 0.0 ? 1e-8 / ratio : std::numeric_limits<double>::infinity(), 1.0,
              where);
        }

        // --- derivative identities, on and (optionally) off the manifold ---
        Vec24 x_off = x;
        x_off.tail(nfree) += 0.1 * ci::RandomUniform(rng, nfree, 1.0);
        const Eigen::VectorXd mu = ci::RandomUniform(rng, m, 1.0);
        for (int pass = 0; pass < (options.off_manifold ? 2 : 1); ++pass) {
          const Vec24& xp = pass == 0 ? x : x_off;
          const std::string suffix = pass == 0 ? "" : "_off";
          const Eigen::MatrixXd Gp = ci::Jacobian(*joint, xp, t0);
          // G against central differences of Φ
          double err = 0.0;
          for (int col = first; col < n; ++col) {
            Vec24 xa = xp, xb = xp;
            xa(col) += h;
            xb(col) -= h;
            const Eigen::VectorXd d = (ci::Phi(*joint, xa, t0) - ci::Phi(*joint, xb, t0)) / (2 * h);
            err = std::max(err, ci::MaxAbs(d - Gp.col(col)));
          }
          report.Record("G_fd" + suffix, err, tol_first, where);
          // γ against −d²/dε² Φ(x + εẋ, t + ε)
          const Eigen::VectorXd d2 =
              (ci::Phi(*joint, xp + eps * xdot, t0 + eps) - 2.0 * ci::Phi(*joint, xp, t0) +
               ci::Phi(*joint, xp - eps * xdot, t0 - eps)) /
              (eps * eps);
          const Eigen::VectorXd gamma = ci::Gamma(*joint, xp, xdot, t0);
          report.Record("gamma_fd" + suffix, ci::MaxAbs(gamma + d2), tol_second, where);
          // H against central differences of Gᵀμ
          const Eigen::MatrixXd H = ci::Hessian(*joint, xp, mu, t0);
          const double mu1 = std::max(1.0, mu.lpNorm<1>());
          err = 0.0;
          for (int col = first; col < n; ++col) {
            Vec24 xa = xp, xb = xp;
            xa(col) += h;
            xb(col) -= h;
            const Eigen::VectorXd d = (ci::Jacobian(*joint, xa, t0).transpose() * mu -
                                       ci::Jacobian(*joint, xb, t0).transpose() * mu) /
                                      (2 * h);
            err = std::max(err, ci::MaxAbs(d.tail(nfree) - H.col(col).tail(nfree)));
          }
          report.Record("hessian_fd" + suffix, err, mu1 * tol_first, where);
          if (pass == 0) {
            const Eigen::MatrixXd Hf = H.bottomRightCorner(nfree, nfree);
            report.Record("hessian_sym", ci::MaxAbs(Hf - Hf.transpose()), mu1 * delta, where);
            // adds rather than overwrites
            Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, n);
            Eigen::MatrixXd HB = B;
            joint->AddHessianContraction(ci::PairInput(xp, nullptr, t0).get(), mu, HB);
            report.Record("hessian_adds", ci::MaxAbs((HB - B - H).bottomRightCorner(nfree, nfree)),
                          mu1 * delta * (1.0 + ci::MaxAbs(B)), where);
            if (joint->is_quadratic()) {
              const Eigen::MatrixXd H_off = ci::Hessian(*joint, x_off, mu, t0);
              report.Record("hessian_const",
                            ci::MaxAbs((H_off - H).bottomRightCorner(nfree, nfree)), mu1 * delta,
                            where);
              double gerr = 0.0;
              for (int k = 0; k < m; ++k) {
                const Eigen::MatrixXd Hk = ci::Hessian(*joint, xp, Eigen::VectorXd::Unit(m, k), t0);
                gerr = std::max(gerr, std::abs(gamma(k) + xdot.dot(Hk * xdot)));
              }
              report.Record("gamma_hessian", gerr, delta * s * s, where);
            }
          }
        }
        // ν against −∂Φ/∂t
        report.Record(
            "nu_fd",
            ci::MaxAbs(nu + (ci::Phi(*joint, x, t0 + h) - ci::Phi(*joint, x, t0 - h)) / (2 * h)),
            tol_first, where);

        // --- joint coordinates ---
        if (by_coordinates && nv > 0) {
          Eigen::VectorXd q(nq);
          joint->CalcPositions(ci::PairInput(x, nullptr, t0).get(), q);
          report.Record("positions", ci::MaxAbs(q - q0), delta, where);
          const Eigen::MatrixXd V = ci::VelocityMap(*joint, x, t0);
          report.Record("velocity_map", ci::MaxAbs(V.rightCols(nfree) * xdot.tail(nfree) - v),
                        delta * s, where);
          Eigen::VectorXd bias(nv);
          joint->CalcVelocityMapBias(ci::PairInput(x, &xdot, t0).get(), bias);

          Vec24 xa, xb, xdota, xdotb;
          Eigen::VectorXd va, vb;
          state_at(t0 + h, &xa, &xdota, &va);
          state_at(t0 - h, &xb, &xdotb, &vb);
          const double scale = 1.0 + V.cwiseAbs().rowwise().sum().maxCoeff();
          // V̇ ẋ with V̇ = d/dt V(x(t)) by central differences
          const Eigen::VectorXd bias_V =
              (ci::VelocityMap(*joint, xa, t0 + h) - ci::VelocityMap(*joint, xb, t0 - h))
                  .rightCols(nfree) *
              xdot.tail(nfree) / (2 * h);
          report.Record("bias_fd_V", ci::MaxAbs(bias - bias_V), scale * tol_first, where);
          // v̇ − V ẍ, both by central differences of the exact v(t), ẋ(t)
          const Eigen::VectorXd vdot = (va - vb) / (2 * h);
          const Vec24 xddot = (xdota - xdotb) / (2 * h);
          report.Record("bias_traj",
                        ci::MaxAbs(bias - (vdot - V.rightCols(nfree) * xddot.tail(nfree))),
                        scale * tol_first, where);
        }
      } catch (const std::exception& e) {
        report.exceptions.push_back(where + ": " + e.what());
      }
    }
  }
  return report;
}

/// CheckJointConformance with one gtest expectation per check (and none thrown), whose message
/// names the check, the joint and the worst sample.
inline JointConformanceReport ExpectJointConforms(const JointMaker& make, const JointSpec& spec,
                                                  const JointConformanceOptions& options = {}) {
  JointConformanceReport report = CheckJointConformance(make, spec, options);
  for (const auto& [name, check] : report.checks) {
    EXPECT_LE(check.worst_ratio, 1.0) << "conformance check '" << name << "' failed for joint '"
                                      << spec.name << "' (" << spec.type << "): " << check.worst;
  }
  EXPECT_TRUE(report.exceptions.empty()) << report.Summary();
  EXPECT_FALSE(report.checks.empty()) << "no conformance check ran for joint '" << spec.name << "'";
  return report;
}

}  // namespace orthodyn::testing
