// The example acme.screw plugin, loaded from its shared library: derivatives against finite
// differences at random admissible states, joint coordinates, the nut on a vertical screw against
// the one-degree-of-freedom closed form, and a nut spun over several turns.

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <orthodyn/testing/joint_conformance.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <utility>

#include "orthodyn/core/error.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/joint_inputs.h"
#include "orthodyn/solvers/rattle.h"
#include "orthodyn/solvers/workspace.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr int kN = 2 * kBodyCoords;  // the joint's coordinates: parent, then child
using Vec24 = Eigen::Matrix<double, kN, 1>;

// One registry with the plugin, loaded once for the whole test program.
const JointRegistry& Registry() {
  static const JointRegistry* registry = [] {
    auto* r = new JointRegistry;
    r->LoadPlugin(ORTHODYN_TEST_SCREW_PLUGIN);
    return r;
  }();
  return *registry;
}

JointSpec ScrewSpec(double pitch, const Mat34& X_PJ, const Mat34& X_CJ,
                    BodyIndex parent = BodyIndex(0), BodyIndex child = BodyIndex(1)) {
  JointSpec spec;
  spec.name = "thread";
  spec.type = "acme.screw";
  spec.bodies = {parent, child};
  spec.X_PJ = X_PJ;
  spec.X_CJ = X_CJ;
  spec.attributes["pitch"] = fmt::format("{:.17g}", pitch);
  spec.source = "screw_joint_test";
  return spec;
}

// Evaluations of a two-body joint at stacked (x_P, x_C), (ẋ_P, ẋ_C).
struct Eval {
  const Joint& joint;

  JointInput Input(const Vec24& x, const Vec24* xdot, const double** xp, const double** vp) const {
    xp[0] = x.data();
    xp[1] = x.data() + kBodyCoords;
    JointInput in;
    in.x = xp;
    if (xdot != nullptr) {
      vp[0] = xdot->data();
      vp[1] = xdot->data() + kBodyCoords;
      in.xdot = vp;
    }
    return in;
  }
  Eigen::VectorXd Phi(const Vec24& x) const {
    const double *xp[2], *vp[2];
    Eigen::VectorXd phi(joint.num_rows());
    joint.CalcResidual(Input(x, nullptr, xp, vp), phi);
    return phi;
  }
  Eigen::MatrixXd G(const Vec24& x) const {
    const double *xp[2], *vp[2];
    Eigen::MatrixXd G(joint.num_rows(), kN);
    joint.CalcJacobian(Input(x, nullptr, xp, vp), G);
    return G;
  }
  Eigen::VectorXd Gamma(const Vec24& x, const Vec24& xdot) const {
    const double *xp[2], *vp[2];
    Eigen::VectorXd gamma(joint.num_rows());
    joint.CalcGamma(Input(x, &xdot, xp, vp), gamma);
    return gamma;
  }
  Eigen::MatrixXd H(const Vec24& x, const Eigen::VectorXd& mu) const {
    const double *xp[2], *vp[2];
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(kN, kN);
    joint.AddHessianContraction(Input(x, nullptr, xp, vp), mu, H);
    return H;
  }
  double Q(const Vec24& x) const {
    const double *xp[2], *vp[2];
    Eigen::VectorXd q(1);
    joint.CalcPositions(Input(x, nullptr, xp, vp), q);
    return q[0];
  }
  Eigen::MatrixXd V(const Vec24& x) const {
    const double *xp[2], *vp[2];
    Eigen::MatrixXd V(1, kN);
    joint.CalcVelocityMap(Input(x, nullptr, xp, vp), V);
    return V;
  }
  double Bias(const Vec24& x, const Vec24& xdot) const {
    const double *xp[2], *vp[2];
    Eigen::VectorXd b(1);
    joint.CalcVelocityMapBias(Input(x, &xdot, xp, vp), b);
    return b[0];
  }
};

Mat34 RandomFrame(std::mt19937& rng) {
  Mat34 X;
  X << testing::RandomRotation(rng), testing::RandomVector(rng, 0.5);
  return X;
}

Mat3 Rz(double theta) { return ExpSkew(theta * Vec3::UnitZ()); }

// A state on the screw's constraint manifold, with an admissible velocity, built from the joint
// kinematics rather than from the joint's own functions. The parent is the world if `world`.
struct Admissible {
  Vec24 x, xdot;
  double theta, thetadot;
  Mat3 R_Jp, R_Jc;
  Vec3 d, omega_P, omega_C;
};

Admissible RandomAdmissible(std::mt19937& rng, const JointSpec& spec, double pitch, bool world) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const double k = pitch / kTwoPi;
  Admissible s;
  const Mat3 R_P = world ? Mat3::Identity() : testing::RandomRotation(rng);
  const Vec3 a_P = world ? Vec3::Zero() : testing::RandomVector(rng, 1.0);
  s.omega_P = world ? Vec3::Zero() : testing::RandomVector(rng, 1.0);
  const Vec3 v_P = world ? Vec3::Zero() : testing::RandomVector(rng, 1.0);
  // Inside |θ| < π: a joint outside a model has no reference angle and reads the principal value.
  s.theta = 2.5 * uniform(rng);
  s.thetadot = 2.0 * uniform(rng);

  const Mat3 R_PJ = spec.X_PJ.leftCols<3>(), R_CJ = spec.X_CJ.leftCols<3>();
  const Vec3 p_PJ = spec.X_PJ.col(3), p_CJ = spec.X_CJ.col(3);
  s.R_Jp = R_P * R_PJ;
  const Vec3 o_Jp = R_P * p_PJ + a_P;
  const Vec3 u3 = s.R_Jp.col(2);
  s.R_Jc = s.R_Jp * Rz(s.theta);
  s.d = k * s.theta * u3;
  const Vec3 o_Jc = o_Jp + s.d;
  const Mat3 R_C = s.R_Jc * R_CJ.transpose();
  const Vec3 a_C = o_Jc - R_C * p_CJ;

  // Velocities: ω_C = ω_P + θ̇ u3; the child origin moves with the parent frame plus k θ̇ u3.
  s.omega_C = s.omega_P + s.thetadot * u3;
  const Vec3 odot_Jp = v_P + s.omega_P.cross(R_P * p_PJ);
  const Vec3 odot_Jc = odot_Jp + s.omega_P.cross(s.d) + k * s.thetadot * u3;
  const Vec3 v_C = odot_Jc - s.omega_C.cross(R_C * p_CJ);

  Mat34 X_P, X_C, Xdot_P, Xdot_C;
  X_P << R_P, a_P;
  X_C << R_C, a_C;
  Xdot_P << Skew(s.omega_P) * R_P, v_P;
  Xdot_C << Skew(s.omega_C) * R_C, v_C;
  s.x << Eigen::Map<const Vec12>(X_P.data()), Eigen::Map<const Vec12>(X_C.data());
  s.xdot << Eigen::Map<const Vec12>(Xdot_P.data()), Eigen::Map<const Vec12>(Xdot_C.data());
  return s;
}

class ScrewJointDerivatives : public ::testing::TestWithParam<bool> {};  // param: parent is world

// (b) G against central differences of Φ, γ against −d²/dε² Φ(x + ε ẋ), the Hessian contraction
// against central differences of Gᵀμ, at random admissible states and random joint frames.
//
// Tolerances follow from the difference steps, with |x| ≲ 3 so that Φ and G are evaluated with
// round-off δ ≈ 1e-15:
// - G: central difference, step h = 1e-6: truncation h²/6 |Φ'''| ≈ 1e-12, round-off δ/h ≈ 1e-9;
//   tolerance 2e-8 on entries of size ≲ 3.
// - γ: second difference with Richardson extrapolation, (4 D(ε) − D(2ε))/3 with ε = 1e-3:
//   truncation O(ε⁴) ≈ 1e-12 |Φ⁽⁶⁾|, round-off (5/3) · 4δ/ε² ≈ 7e-9; tolerance 5e-8 (1 + |γ|).
//   Also against −d/dε [G(x + ε ẋ) ẋ] (central, ε = 1e-6: ≈ δ/ε ≈ 1e-9; tolerance 2e-8 (1 + |γ|)).
// - H: central differences of Gᵀμ, step 1e-6: round-off ≈ 1e-9; tolerance 2e-8 on entries ≲ 3.
TEST_P(ScrewJointDerivatives, MatchFiniteDifferencesAtAdmissibleStates) {
  const bool world = GetParam();
  std::mt19937 rng(world ? 7 : 11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE(::testing::Message() << "trial " << trial);
    const double pitch = 0.05 + 0.5 * std::abs(uniform(rng));  // coarse, so that Φ5 matters
    const double sign = trial % 2 == 0 ? 1.0 : -1.0;           // right- and left-handed threads
    const JointSpec spec = ScrewSpec(sign * pitch, RandomFrame(rng), RandomFrame(rng),
                                     world ? kWorld : BodyIndex(0), BodyIndex(1));
    const std::unique_ptr<Joint> joint = Registry().Create(spec);
    const Eval eval{*joint};
    const Admissible s = RandomAdmissible(rng, spec, sign * pitch, world);

    // On the manifold, moving admissibly.
    const Eigen::MatrixXd G = eval.G(s.x);
    EXPECT_LE(eval.Phi(s.x).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LE((G * s.xdot).cwiseAbs().maxCoeff(), 1e-13);

    // G = ∂Φ/∂x.
    const double h = 1e-6;
    Eigen::MatrixXd G_fd(joint->num_rows(), kN);
    for (int i = 0; i < kN; ++i) {
      Vec24 xp = s.x, xm = s.x;
      xp[i] += h;
      xm[i] -= h;
      G_fd.col(i) = (eval.Phi(xp) - eval.Phi(xm)) / (2.0 * h);
    }
    EXPECT_LE((G - G_fd).cwiseAbs().maxCoeff(), 2e-8);

    // γ = −ẋᵀ ∇²Φ ẋ = −d²/dε² Φ(x + ε ẋ) at ε = 0.
    const Eigen::VectorXd gamma = eval.Gamma(s.x, s.xdot);
    const auto second = [&](double e) -> Eigen::VectorXd {
      const Vec24 xp = s.x + e * s.xdot, xm = s.x - e * s.xdot;
      return (eval.Phi(xp) - 2.0 * eval.Phi(s.x) + eval.Phi(xm)) / (e * e);
    };
    const double e = 1e-3;
    const Eigen::VectorXd gamma_fd = -(4.0 * second(e) - second(2.0 * e)) / 3.0;
    EXPECT_LE((gamma - gamma_fd).cwiseAbs().maxCoeff(), 5e-8 * (1.0 + gamma.cwiseAbs().maxCoeff()))
        << "gamma    " << gamma.transpose() << "\ngamma_fd " << gamma_fd.transpose();
    const double eg = 1e-6;
    const Eigen::VectorXd gamma_fd1 =
        -(eval.G(s.x + eg * s.xdot) - eval.G(s.x - eg * s.xdot)) * s.xdot / (2.0 * eg);
    EXPECT_LE((gamma - gamma_fd1).cwiseAbs().maxCoeff(),
              2e-8 * (1.0 + gamma.cwiseAbs().maxCoeff()));

    // H(μ) = Σ μ_k ∇²Φ_k = ∂(Gᵀμ)/∂x, symmetric, and ẋᵀ H(e_k) ẋ = −γ_k.
    Eigen::VectorXd mu(joint->num_rows());
    for (int k = 0; k < mu.size(); ++k) mu[k] = uniform(rng);
    const Eigen::MatrixXd H = eval.H(s.x, mu);
    Eigen::MatrixXd H_fd(kN, kN);
    for (int i = 0; i < kN; ++i) {
      Vec24 xp = s.x, xm = s.x;
      xp[i] += h;
      xm[i] -= h;
      H_fd.col(i) = (eval.G(xp).transpose() * mu - eval.G(xm).transpose() * mu) / (2.0 * h);
    }
    EXPECT_LE((H - H_fd).cwiseAbs().maxCoeff(), 2e-8);
    EXPECT_LE((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-13);
    for (int k = 0; k < joint->num_rows(); ++k) {
      const Eigen::MatrixXd Hk = eval.H(s.x, Eigen::VectorXd::Unit(joint->num_rows(), k));
      EXPECT_NEAR(s.xdot.dot(Hk * s.xdot), -gamma[k], 1e-12 * (1.0 + std::abs(gamma[k])));
    }
  }
}

// Joint coordinates, against the kinematics the admissible state was built from and the
// CONVENTIONS of core/joint.h: q = θ, v = q̇, R_rel = Rot(e_z, q), p_rel = k q e_z.
TEST_P(ScrewJointDerivatives, JointCoordinatesFollowTheConventions) {
  const bool world = GetParam();
  std::mt19937 rng(world ? 17 : 19);
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE(::testing::Message() << "trial " << trial);
    const double pitch = 0.3;
    const JointSpec spec = ScrewSpec(pitch, RandomFrame(rng), RandomFrame(rng),
                                     world ? kWorld : BodyIndex(0), BodyIndex(1));
    const std::unique_ptr<Joint> joint = Registry().Create(spec);
    const Eval eval{*joint};
    const Admissible s = RandomAdmissible(rng, spec, pitch, world);

    EXPECT_NEAR(eval.Q(s.x), s.theta, 1e-13);
    const Eigen::MatrixXd V = eval.V(s.x);
    EXPECT_NEAR((V * s.xdot)(0), s.thetadot, 1e-13);
    // V is the gradient of q, and V̇ ẋ = d/dε [V(x + ε ẋ) ẋ] (central, ε = 1e-6: ≈ 1e-9).
    const double h = 1e-6;
    for (int i = 0; i < kN; ++i) {
      Vec24 xp = s.x, xm = s.x;
      xp[i] += h;
      xm[i] -= h;
      EXPECT_NEAR(V(0, i), (eval.Q(xp) - eval.Q(xm)) / (2.0 * h), 2e-8) << "column " << i;
    }
    const double bias_fd =
        ((eval.V(s.x + h * s.xdot) - eval.V(s.x - h * s.xdot)) * s.xdot)(0) / (2.0 * h);
    EXPECT_NEAR(eval.Bias(s.x, s.xdot), bias_fd, 2e-8);

    Eigen::VectorXd q(1), v(1);
    q[0] = s.theta;
    v[0] = s.thetadot;
    Mat34 X_JpJc;
    joint->CalcRelativePose(q, &X_JpJc);
    EXPECT_LE((X_JpJc.leftCols<3>() - s.R_Jp.transpose() * s.R_Jc).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LE((X_JpJc.col(3) - s.R_Jp.transpose() * s.d).cwiseAbs().maxCoeff(), 1e-13);
    Vec3 omega_rel, pdot_rel;
    joint->CalcRelativeVelocity(q, v, &omega_rel, &pdot_rel);
    EXPECT_LE((omega_rel - s.R_Jp.transpose() * (s.omega_C - s.omega_P)).norm(), 1e-13);
    // ṗ_rel = d/dt (R_Jpᵀ d) = R_Jpᵀ (ḋ − ω_P × d), with ḋ from the state's velocities.
    const Vec3 d_dot =
        (Eigen::Map<const Mat34>(s.xdot.data() + kBodyCoords) * Homogeneous(spec.X_CJ.col(3))) -
        (Eigen::Map<const Mat34>(s.xdot.data()) * Homogeneous(spec.X_PJ.col(3)));
    EXPECT_LE((pdot_rel - s.R_Jp.transpose() * (d_dot - s.omega_P.cross(s.d))).norm(), 1e-13);
  }
}

INSTANTIATE_TEST_SUITE_P(ParentBodyOrWorld, ScrewJointDerivatives, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& param) {
                           return param.param ? std::string("WorldParent")
                                              : std::string("BodyParent");
                         });

// The generic conformance suite the built-ins pass (orthodyn/testing/joint_conformance.h), which
// also checks away from the manifold and the velocity-map bias along accelerated trajectories. It
// places the child through the joint's own coordinates, so it complements the independent
// placement above.
TEST(ScrewJoint, PassesTheJointConformanceSuite) {
  std::mt19937 rng(5);
  for (const double pitch : {0.02, -0.3}) {
    SCOPED_TRACE(::testing::Message() << "pitch " << pitch);
    const JointSpec spec = ScrewSpec(pitch, RandomFrame(rng), RandomFrame(rng));
    const testing::JointConformanceReport report =
        testing::ExpectJointConforms([](const JointSpec& s) { return Registry().Create(s); }, spec);
    // Every check of a non-quadratic joint with coordinates ran.
    for (const char* check : {"phi", "G_fd", "gamma_fd", "hessian_fd", "positions", "velocity_map",
                              "bias_fd_V", "bias_traj"}) {
      EXPECT_EQ(report.checks.count(check), 1u) << check;
    }
  }
}

TEST(ScrewJoint, ResidualIsTheAxialSlideMinusLeadTimesTheAngle) {
  const double pitch = 0.01;
  const std::unique_ptr<Joint> joint =
      Registry().Create(ScrewSpec(pitch, Mat34::Identity(), Mat34::Identity()));
  const Eval eval{*joint};
  // Parent at the world frame; the child turned by 0.5 rad and raised by 1 mm: Φ5 = 1e-3 − k 0.5.
  Mat34 X_P = Mat34::Identity(), X_C;
  X_C << Rz(0.5), Vec3(0.0, 0.0, 1e-3);
  Vec24 x;
  x << Eigen::Map<const Vec12>(X_P.data()), Eigen::Map<const Vec12>(X_C.data());
  const Eigen::VectorXd phi = eval.Phi(x);
  EXPECT_LE(phi.head<4>().cwiseAbs().maxCoeff(), 1e-16);
  EXPECT_NEAR(phi[4], 1e-3 - pitch / kTwoPi * 0.5, 1e-16);
}

TEST(ScrewJoint, RejectsABadSpecNamingTheJoint) {
  const auto create = [](JointSpec spec) { return Registry().Create(spec); };
  JointSpec missing = ScrewSpec(0.01, Mat34::Identity(), Mat34::Identity());
  missing.attributes.clear();
  EXPECT_THAT([&] { create(missing); },
              ThrowsMessage<ModelError>(AllOf(HasSubstr("screw_joint_test: joint 'thread'"),
                                              HasSubstr("missing attribute 'pitch'"))));
  const std::pair<const char*, const char*> bad_pitches[] = {
      {"abc", "not a number"}, {"", "not a number"},  {"0.01m", "not a number"},
      {"nan", "not finite"},   {"inf", "not finite"},
  };
  for (const auto& [text, what] : bad_pitches) {
    JointSpec bad = ScrewSpec(0.01, Mat34::Identity(), Mat34::Identity());
    bad.attributes["pitch"] = text;
    EXPECT_THAT([&] { create(bad); },
                ThrowsMessage<ModelError>(AllOf(HasSubstr("screw_joint_test: joint 'thread'"),
                                                HasSubstr("'pitch' = '" + std::string(text) + "'"),
                                                HasSubstr(what))))
        << text;
  }
  JointSpec spaced = ScrewSpec(0.01, Mat34::Identity(), Mat34::Identity());
  spaced.attributes["pitch"] = " 2.5e-3 ";
  EXPECT_NO_THROW(create(spaced));

  JointSpec three = ScrewSpec(0.01, Mat34::Identity(), Mat34::Identity());
  three.bodies.push_back(BodyIndex(2));
  EXPECT_THAT([&] { create(three); },
              ThrowsMessage<ModelError>(
                  AllOf(HasSubstr("joint 'thread'"), HasSubstr("expected exactly 2 bodies"))));
  JointSpec tilted = ScrewSpec(0.01, Mat34::Identity(), Mat34::Identity());
  tilted.axis = Vec3::UnitX();
  EXPECT_THAT([&] { create(tilted); },
              ThrowsMessage<ModelError>(
                  AllOf(HasSubstr("joint 'thread'"), HasSubstr("z axis of the joint frame"))));
  JointSpec sheared = ScrewSpec(0.01, Mat34::Identity(), Mat34::Identity());
  sheared.X_CJ(0, 1) = 0.1;
  EXPECT_THAT([&] { create(sheared); },
              ThrowsMessage<ModelError>(AllOf(HasSubstr("joint 'thread'"), HasSubstr("X_CJ"),
                                              HasSubstr("not orthonormal"))));
}

// (c) A nut on a vertical screw fixed to the world. Lead k = pitch / 2π; the nut (mass m, axial
// moment I_z, centre of mass on the axis) has one degree of freedom, z = k θ, with
//   T = ½ m ż² + ½ I_z θ̇² = ½ (m + I_z / k²) ż²,   V = m g z,
// so (m + I_z / k²) z̈ = −m g:  z̈ = −m g k² / (m k² + I_z) (constant), θ̈ = z̈ / k.
struct Nut {
  static constexpr double kMass = 0.5;      // kg
  static constexpr double kPitch = 0.0025;  // m per turn
  static constexpr double kGravity = 9.81;  // m/s²
  static constexpr double kIx = 2.2009e-4;  // kg m², a steel ring 80 mm × 20 mm × 13.5 mm
  static constexpr double kIz = 4.25e-4;
  static double Lead() { return kPitch / kTwoPi; }
  static double AxialAcceleration() {
    const double k = Lead();
    return -kMass * kGravity * k * k / (kMass * k * k + kIz);
  }

  explicit Nut(double gravity = kGravity) {
    ModelBuilder builder;
    body = builder.AddBody(Body("nut", kMass, Vec3::Zero(), Vec3(kIx, kIx, kIz).asDiagonal()));
    builder.AddJoint(
        Registry().Create(ScrewSpec(kPitch, Mat34::Identity(), Mat34::Identity(), kWorld, body)));
    builder.SetGravity(Vec3(0.0, 0.0, -gravity));
    model = std::make_unique<Model>(std::move(builder).Build());
  }
  // At rest at angle θ0, on the thread: z0 = k θ0.
  State At(double theta0) const {
    State state(*model);
    state.SetBody(body, Rz(theta0), Vec3(0.0, 0.0, Lead() * theta0), Vec3::Zero(), Vec3::Zero());
    return state;
  }

  BodyIndex body;
  std::unique_ptr<Model> model;
};

TEST(ScrewJoint, ForwardDynamicsAtRestMatchesTheOneDofClosedForm) {
  const Nut nut;
  Workspace ws(*nut.model);
  for (const double theta0 : {0.0, 1.0, -2.0}) {
    SCOPED_TRACE(::testing::Message() << "theta0 " << theta0);
    const State state = nut.At(theta0);
    CalcForwardDynamics(*nut.model, state, &ws);
    const Eigen::Map<const Mat34> Xddot(ws.xddot.data());
    const double zddot = Nut::AxialAcceleration();
    EXPECT_NEAR(Xddot(2, 3), zddot, 1e-10 * std::abs(zddot));
    EXPECT_LE(Xddot.col(3).head<2>().norm(), 1e-12);  // no sideways acceleration
    // At rest, R̈ = θ̈ j(e_z) R with θ̈ = z̈ / k.
    const double thetaddot = zddot / Nut::Lead();
    const Mat3 Rddot_expected = thetaddot * Skew(Vec3::UnitZ()) * Rz(theta0);
    EXPECT_LE((Xddot.leftCols<3>() - Rddot_expected).cwiseAbs().maxCoeff(),
              1e-10 * std::abs(thetaddot));
  }
}

TEST(ScrewJoint, RattleKeepsTheNutOnTheThread) {
  const Nut nut;
  const Model& model = *nut.model;
  State state = nut.At(0.0);
  RattleOptions options;
  options.track_energy = true;
  Rattle rattle(model, options);
  JointInputs inputs(model);
  Eigen::VectorXd phi(model.num_joint_rows());
  const double h = 1e-3;
  const double k = Nut::Lead();
  double theta = 0.0;
  for (int n = 0; n < 1000; ++n) {
    rattle.Step(&state, h);
    inputs.Bind(state.x, nullptr, state.t);
    CalcJointResiduals(model, inputs, phi);
    ASSERT_LE(phi.cwiseAbs().maxCoeff(), 1e-10) << "step " << n;
    // The screw relation, with θ read from R independently of the joint: z − z0 = k θ.
    const Mat3 R = state.R(nut.body);
    theta = std::atan2(R(1, 0), R(0, 0));
    const Vec3 a = state.a(nut.body);
    ASSERT_NEAR(a.z(), k * theta, 1e-10) << "step " << n;
    ASSERT_LE(a.head<2>().norm(), 1e-10) << "step " << n;
    ASSERT_LE(std::abs(R(2, 2) - 1.0), 1e-10) << "step " << n;
  }
  EXPECT_LE(rattle.stats().max_position_residual, 1e-10);
  // It fell and turned, within half a turn, where the atan2 above reads θ without counting turns.
  EXPECT_LT(theta, -1.0);
  EXPECT_GT(theta, -0.5 * kTwoPi);
  // The motion itself: constant acceleration z = ½ z̈ t². RATTLE is second order in maximal
  // coordinates (the rotation is not linear in x); the error at h = 1e-3 is ≈ 2e-6 relative.
  const double z_exact = 0.5 * Nut::AxialAcceleration() * state.t * state.t;
  EXPECT_NEAR(state.a(nut.body).z(), z_exact, 1e-5 * std::abs(z_exact));
  // RATTLE's energy error is O(h²) and bounded (symplectic): ≈ 2e-6 of the potential energy
  // released at h = 1e-3.
  EXPECT_TRUE(rattle.stats().energy_defined);
  EXPECT_LE(rattle.stats().max_energy_error, 1e-5 * Nut::kMass * Nut::kGravity * std::abs(z_exact));
}

// A nut spun on the screw without gravity turns uniformly, θ = θ̇₀ t, and advances z = k θ. Over
// three turns the screw row must follow θ through ±π and beyond: with the principal value of atan2
// it pulled the nut back by one pitch at every half turn. θ is read through JointSpace (the joint's
// unwrapped coordinate) and checked against turns counted here from R alone.
TEST(ScrewJoint, AdvancesOnePitchPerTurnOverThreeTurns) {
  const Nut nut(/*gravity=*/0.0);
  const Model& model = *nut.model;
  const JointSpace space(model);
  State state(model);
  const double thetadot0 = kTwoPi;  // one turn per second
  space.SetState(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, thetadot0), &state);
  Rattle rattle(model);
  JointInputs inputs(model);
  Eigen::VectorXd phi(model.num_joint_rows()), q;
  const double h = 1e-3;
  const int steps = 3000;  // 3 s: three turns
  const double k = Nut::Lead();
  int turns = 0;  // counted here from R alone
  double previous = 0.0;
  for (int n = 0; n < steps; ++n) {
    rattle.Step(&state, h);
    inputs.Bind(state.x, nullptr, state.t, &state.reference_positions);
    CalcJointResiduals(model, inputs, phi);
    ASSERT_LE(phi.cwiseAbs().maxCoeff(), 1e-12) << "step " << n;
    space.GetPositions(state, &q);
    // Each step turns by θ̇₀ h ≈ 0.006 rad, far below π: a jump of the principal value by ≈ 2π is a
    // turn.
    const Mat3 R = state.R(nut.body);
    const double principal = std::atan2(R(1, 0), R(0, 0));
    if (principal - previous < -0.5 * kTwoPi) ++turns;
    if (principal - previous > 0.5 * kTwoPi) --turns;
    previous = principal;
    const double theta_counted = principal + kTwoPi * turns;
    // Both are the same atan2 plus whole turns, up to round-off: a few ε |θ| ≲ 1e-14.
    ASSERT_NEAR(q[0], theta_counted, 1e-13) << "step " << n;
    // z − k θ is Φ5 for these frames.
    ASSERT_NEAR(state.a(nut.body).z(), k * q[0], 1e-12) << "step " << n;
    ASSERT_LE(state.a(nut.body).head<2>().norm(), 1e-12) << "step " << n;
  }
  EXPECT_LE(rattle.stats().max_position_residual, 1e-12);
  // Three turns and three pitches. RATTLE is second order: the rate θ̇ is off by O((θ̇₀ h)²)
  // relative, (θ̇₀ h)² ≈ 4e-5, so after θ ≈ 19 rad the angle is within ≈ 19 · 4e-5 ≈ 7e-4 rad (it
  // is off by 1.2e-4, about (θ̇₀ h)² / 6 relative).
  const double theta_end = 3.0 * kTwoPi;
  const double tolerance = theta_end * (thetadot0 * h) * (thetadot0 * h);
  EXPECT_NEAR(q[0], theta_end, tolerance);
  EXPECT_NEAR(state.a(nut.body).z(), 3.0 * Nut::kPitch, k * tolerance);
}

}  // namespace
}  // namespace orthodyn
