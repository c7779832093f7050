#include "orthodyn/solvers/tangent_kkt_solver.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <limits>
#include <random>

#include "orthodyn/core/error.h"
#include "orthodyn/core/force_element.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/redundant_rows.h"
#include "orthodyn/solvers/workspace.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

struct Chain {
  Model model;
  std::vector<std::pair<Vec3, Vec3>> pivots;  // (parent point, child point) per joint
};

// world —s— b0 —s— b1 —s— b2, random geometry; body 1 violates the triangle inequality.
Chain MakeChain(std::mt19937& rng) {
  ModelBuilder builder;
  std::vector<std::pair<Vec3, Vec3>> pivots;
  BodyIndex parent = kWorld;
  for (int i = 0; i < 3; ++i) {
    const Vec3 moments = (i == 1) ? Vec3(1.0, 1.0, 3.0) : Vec3(0.5, 0.6, 0.9) * (1.0 + 0.3 * i);
    const BodyIndex b =
        builder.AddBody(Body("b" + std::to_string(i), 1.0 + 0.5 * i,
                             testing::RandomVector(rng, 0.3), Mat3(moments.asDiagonal())));
    const Vec3 p_P = testing::RandomVector(rng, 0.5), p_C = testing::RandomVector(rng, 0.5);
    builder.AddJoint(testing::Spherical("s" + std::to_string(i), parent, b, p_P, p_C));
    pivots.emplace_back(p_P, p_C);
    parent = b;
  }
  builder.SetGravity(Vec3(0.0, 0.0, -9.81));
  builder.AddForceElement(std::make_unique<BodyWrench>("push", BodyIndex(2), Vec3(0.1, 0.2, 0.3),
                                                       Vec3(1.0, -2.0, 0.5), Vec3(0.3, 0.1, -0.2)));
  return {std::move(builder).Build(), pivots};
}

// Places the chain consistently: random rotations and angular velocities, positions and linear
// velocities from the joints.
State RandomChainState(const Chain& chain, std::mt19937& rng) {
  State s(chain.model);
  Vec3 a_parent = Vec3::Zero(), v_parent = Vec3::Zero(), w_parent = Vec3::Zero();
  Mat3 R_parent = Mat3::Identity();
  for (int i = 0; i < 3; ++i) {
    const auto& [p_P, p_C] = chain.pivots[static_cast<size_t>(i)];
    const Mat3 R = testing::RandomRotation(rng);
    const Vec3 w = testing::RandomVector(rng, 2.0);
    const Vec3 pivot = R_parent * p_P + a_parent;
    const Vec3 pivot_velocity = v_parent + w_parent.cross(R_parent * p_P);
    const Vec3 a = pivot - R * p_C;
    const Vec3 v = pivot_velocity - w.cross(R * p_C);
    s.SetBody(BodyIndex(i), R, a, w, v, VelocityFrame::kWorldAxes);
    R_parent = R;
    a_parent = a;
    v_parent = v;
    w_parent = w;
  }
  return s;
}

// The full 12-per-body saddle-point system [M Gᵀ; G 0][ẍ; −λ] = [f; γ], every row written out from
// the definitions (orthonormality rows rₖᵀrₗ − δₖₗ and point coincidence), solved densely.
struct DenseSolution {
  Eigen::VectorXd xddot, lambda_orth, lambda_joint;
  double condition = 0.0;  // of the saddle-point matrix, in the 2-norm
};

DenseSolution SolveDense(const Chain& chain, const State& s, const Eigen::VectorXd& f) {
  const Model& model = chain.model;
  const int nb = model.num_bodies();
  const int n = 12 * nb, m_orth = 6 * nb, m_joint = 3 * nb;
  const int m = m_orth + m_joint;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + m);
  for (int b = 0; b < nb; ++b) {
    const Mat4& N = model.body(BodyIndex(b)).N();
    for (int k = 0; k < 4; ++k)
      for (int l = 0; l < 4; ++l)
        K.block<3, 3>(12 * b + 3 * k, 12 * b + 3 * l) = N(k, l) * Mat3::Identity();
  }
  rhs.head(n) = f;
  int row = n;
  for (int b = 0; b < nb; ++b) {
    const Mat34 X = s.X(BodyIndex(b)), Xd = s.Xdot(BodyIndex(b));
    for (int k = 0; k < 3; ++k) {
      for (int l = k; l < 3; ++l, ++row) {
        K.block<1, 3>(row, 12 * b + 3 * k) += X.col(l).transpose();
        K.block<1, 3>(row, 12 * b + 3 * l) += X.col(k).transpose();
        rhs(row) = -2.0 * Xd.col(k).dot(Xd.col(l));
      }
    }
  }
  for (int j = 0; j < nb; ++j, row += 3) {
    const auto& [p_P, p_C] = chain.pivots[static_cast<size_t>(j)];
    for (int k = 0; k < 4; ++k) {
      if (j > 0) K.block<3, 3>(row, 12 * (j - 1) + 3 * k) = Homogeneous(p_P)(k) * Mat3::Identity();
      K.block<3, 3>(row, 12 * j + 3 * k) = -Homogeneous(p_C)(k) * Mat3::Identity();
    }
  }
  K.bottomLeftCorner(m, n) = K.block(n, 0, m, n);
  K.topRightCorner(n, m) = K.block(n, 0, m, n).transpose();
  const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
  const Eigen::VectorXd sigma = K.jacobiSvd().singularValues();
  return {sol.head(n), -sol.segment(n, m_orth), -sol.tail(m_joint),
          sigma(0) / sigma(sigma.size() - 1)};
}

class TangentKktSolverBothMethods : public ::testing::TestWithParam<ReducedSolve> {};

TEST_P(TangentKktSolverBothMethods, MatchesTheDenseSaddlePointSolutionWithIndefiniteN) {
  std::mt19937 rng(2024);
  const Chain chain = MakeChain(rng);
  WorkspaceOptions options;
  options.compute_lambda = true;
  Workspace ws(chain.model, MakeKktStructure(chain.model, GetParam()), options);
  for (int trial = 0; trial < 10; ++trial) {
    const State s = RandomChainState(chain, rng);
    CalcForwardDynamics(chain.model, s, &ws);
    Eigen::VectorXd f(chain.model.num_coordinates());
    CalcGeneralizedForces(chain.model, s, f);
    const DenseSolution dense = SolveDense(chain, s, f);
    // The dense system's condition number is modest here (bodies of order 1); 1e-10 leaves room
    // for it while catching any wrong sign or missing term, which shows at order 1.
    EXPECT_LE((ws.xddot - dense.xddot).norm(), 1e-10 * dense.xddot.norm()) << "trial " << trial;
    EXPECT_LE((ws.mu - dense.lambda_joint).norm(), 1e-10 * dense.lambda_joint.norm());
    for (int b = 0; b < 3; ++b) {
      // λ of the row rₖᵀrₗ contributes λ (rₗ, rₖ) to columns (k, l): Λ_kl = λ_kl, Λ_kk = 2 λ_kk.
      const auto l = dense.lambda_orth.segment<6>(6 * b);
      Mat3 Lambda;
      Lambda << 2 * l(0), l(1), l(2), l(1), 2 * l(3), l(4), l(2), l(4), 2 * l(5);
      const Mat3& got = ws.Lambda[static_cast<size_t>(b)];
      EXPECT_LE((got - Lambda).norm(), 1e-10 * Lambda.norm()) << "body " << b;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SchurAndAugmented, TangentKktSolverBothMethods,
                         ::testing::Values(ReducedSolve::kAutomatic, ReducedSolve::kAugmented));

// The same chain solved by a workspace that takes the constant tangent inertia where the
// rotations are exact and by one that always forms M₆ at R̄.
class ConstantTangentInertia : public ::testing::Test {
 protected:
  static WorkspaceOptions FromJointCoordinates() {
    WorkspaceOptions options;
    options.rotations_from_joint_coordinates = true;
    return options;
  }
  std::mt19937 rng_{2025};
  Chain chain_ = MakeChain(rng_);
  Workspace constant_{chain_.model, FromJointCoordinates()};
  Workspace exact_{chain_.model};
};

// States built from rotations: each R is orthonormal to round-off, and every body takes its
// constant tangent inertia. The solution is the dense one as closely as the exact path's (the
// bound above), and the substitution, which perturbs the matrix by at most kRotationRoundOff
// relative, moves the exact path's solution by at most that times the condition number (twice:
// the first-order bound).
TEST_F(ConstantTangentInertia, ServesWhereTheRotationsAreExact) {
  for (int trial = 0; trial < 10; ++trial) {
    const State s = RandomChainState(chain_, rng_);
    CalcForwardDynamics(chain_.model, s, &constant_);
    CalcForwardDynamics(chain_.model, s, &exact_);
    EXPECT_EQ(constant_.num_constant_tangent_inertias(), chain_.model.num_bodies());
    EXPECT_EQ(exact_.num_constant_tangent_inertias(), 0);
    Eigen::VectorXd f(chain_.model.num_coordinates());
    CalcGeneralizedForces(chain_.model, s, f);
    const DenseSolution dense = SolveDense(chain_, s, f);
    EXPECT_LE((constant_.xddot - dense.xddot).norm(), 1e-10 * dense.xddot.norm());
    EXPECT_LE((constant_.mu - dense.lambda_joint).norm(), 1e-10 * dense.lambda_joint.norm());
    const double bound = 2.0 * dense.condition * TangentKktSolver::kRotationRoundOff;
    EXPECT_LE((constant_.xddot - exact_.xddot).norm(), bound * exact_.xddot.norm());
    EXPECT_LE((constant_.mu - exact_.mu).norm(), bound * exact_.mu.norm());
  }
}

// Off the rotations by more than round-off (a stage of an integrator that carries X), the bodies
// get M₆ at R̄ again, and the solve is the exact path's to the last bit.
TEST_F(ConstantTangentInertia, GivesWayWhereTheRotationsAreOffByMoreThanRoundOff) {
  State s = RandomChainState(chain_, rng_);
  CalcForwardDynamics(chain_.model, s, &constant_);  // the constants in place, to be replaced
  for (int b = 0; b < chain_.model.num_bodies(); ++b) {
    // ‖RᵀR − I‖ = 2e-9 for the first body, 100 kRotationRoundOff for the others
    const double stretch = b == 0 ? 1e-9 : 50.0 * TangentKktSolver::kRotationRoundOff;
    s.x.segment<9>(kBodyCoords * b) *= 1.0 + stretch;
  }
  CalcForwardDynamics(chain_.model, s, &constant_);
  CalcForwardDynamics(chain_.model, s, &exact_);
  EXPECT_EQ(constant_.num_constant_tangent_inertias(), 0);
  EXPECT_EQ(constant_.xddot, exact_.xddot);
  EXPECT_EQ(constant_.mu, exact_.mu);
}

TEST(TangentKktSolver, AnalysesOnceAndFactorsOncePerCall) {
  std::mt19937 rng(1);
  const Chain chain = MakeChain(rng);
  Workspace ws(chain.model);
  for (int i = 0; i < 5; ++i) CalcForwardDynamics(chain.model, RandomChainState(chain, rng), &ws);
  EXPECT_EQ(ws.num_symbolic_analyses(), 1);
  EXPECT_EQ(ws.num_numeric_factorizations(), 5);
}

// A free needle has no inertia about its own axis and nothing constrains that spin: the motion is
// undefined, and the step says so by body name instead of returning NaN.
TEST(TangentKktSolver, NamesAFreeBodyWithoutInertiaAboutAnAxis) {
  std::mt19937 rng(6);
  const Mat3 R = testing::RandomRotation(rng);  // off the axes, so the zero pivot is round-off
  const Mat3 J = R * Vec3(0.0, 1.0, 1.0).asDiagonal() * R.transpose();
  const Model model = testing::SingleBody(Body("needle", 1.0, Vec3::Zero(), J));
  Workspace ws(model);
  EXPECT_THAT(ws.solver_method(), HasSubstr("augmented"));
  const State s(model);
  EXPECT_THAT([&] { CalcForwardDynamics(model, s, &ws); },
              ThrowsMessage<NumericalError>(HasSubstr(
                  "body 'needle': the body has no inertia about an axis its joints leave free")));
}

// Two spherical joints between the same pair of bodies: their rows are linearly dependent and S
// is singular. The report names both joints; it never returns a NaN.
TEST(TangentKktSolver, FindsRedundantJointsAndSolvesAsWithoutThem) {
  ModelBuilder builder;
  const BodyIndex a = builder.AddBody(Body("a", 1.0, Vec3::Zero(), Mat3::Identity()));
  const BodyIndex b = builder.AddBody(Body("b", 1.0, Vec3::Zero(), Mat3::Identity()));
  builder.AddJoint(testing::Spherical("hinge", kWorld, a, Vec3::Zero(), Vec3::Zero()));
  builder.AddJoint(testing::Spherical("first", a, b, Vec3(0.5, 0, 0), Vec3(-0.5, 0, 0)));
  builder.AddJoint(testing::Spherical("second", a, b, Vec3(0.5, 0, 0), Vec3(-0.5, 0, 0)));
  builder.SetGravity(Vec3(0, 0, -9.81));
  const Model model = std::move(builder).Build();
  State s(model);
  s.X(b).col(3) = Vec3(1.0, 0.0, 0.0);
  // The later joint's three rows repeat the earlier one's.
  const RedundantRows redundant = FindRedundantRows(model, s);
  ASSERT_EQ(redundant.rows.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(model.joint(redundant.rows[static_cast<size_t>(k)].joint).name(), "second");
    EXPECT_EQ(redundant.rows[static_cast<size_t>(k)].row_of_joint, k);
  }
  EXPECT_THAT(redundant.Describe(model),
              AllOf(HasSubstr("3 redundant constraint rows"), HasSubstr("joint 'second'"),
                    HasSubstr("closing the loop a - b"), ::testing::Not(HasSubstr("'hinge'"))));
  // The motion is that of the model without the repeated joint, to round-off; the repeated
  // joint's multipliers are round-off over the compliance (1e-16 / 1e-8) of the load.
  ModelBuilder single;
  single.AddBody(Body("a", 1.0, Vec3::Zero(), Mat3::Identity()));
  single.AddBody(Body("b", 1.0, Vec3::Zero(), Mat3::Identity()));
  single.AddJoint(testing::Spherical("hinge", kWorld, a, Vec3::Zero(), Vec3::Zero()));
  single.AddJoint(testing::Spherical("first", a, b, Vec3(0.5, 0, 0), Vec3(-0.5, 0, 0)));
  single.SetGravity(Vec3(0, 0, -9.81));
  const Model reference = std::move(single).Build();
  State s_reference(reference);
  s_reference.x = s.x;
  Workspace ws(model), ws_reference(reference);
  CalcForwardDynamics(model, s, &ws);
  CalcForwardDynamics(reference, s_reference, &ws_reference);
  EXPECT_LE((ws.xddot - ws_reference.xddot).lpNorm<Eigen::Infinity>(),
            1e-12 * ws_reference.xddot.lpNorm<Eigen::Infinity>());
  const double load = ws.mu.segment<3>(3).norm();
  EXPECT_GT(load, 1.0);
  EXPECT_LE(ws.mu.segment<3>(6).norm(), 1e-6 * load);
  EXPECT_EQ(ws.redundant_rows().rows.size(), 3u);
}

// Two revolutes on the same pair of bodies: ten rows where five suffice, the second joint's five
// all redundant.
TEST(TangentKktSolver, FindsTwoRevolutesOnTheSamePair) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  const BodyIndex a = builder.AddBody(Body("arm", 1.0, Vec3(0.3, 0, 0), Mat3::Identity()));
  const BodyIndex b = builder.AddBody(Body("hand", 1.0, Vec3(0.2, 0, 0), Mat3::Identity()));
  for (const char* name : {"shoulder", "elbow", "elbow_again"}) {
    JointSpec spec;
    spec.name = name;
    spec.type = "revolute";
    spec.bodies = {std::string(name) == "shoulder" ? kWorld : a,
                   std::string(name) == "shoulder" ? a : b};
    if (spec.bodies[0] == a) spec.X_PJ.col(3) = Vec3(0.6, 0, 0);
    builder.AddJoint(registry.Create(spec));
  }
  builder.SetGravity(Vec3(0, 0, -9.81));
  const Model model = std::move(builder).Build();
  State s(model);
  s.X(b).col(3) = Vec3(0.6, 0, 0);
  const RedundantRows redundant = FindRedundantRows(model, s);
  ASSERT_EQ(redundant.rows.size(), 5u);
  for (const RedundantRows::Entry& e : redundant.rows) {
    EXPECT_EQ(model.joint(e.joint).name(), "elbow_again");
  }
}

// An arm of two revolutes (optionally with a redundant second elbow), every length times
// `length` and every mass times `mass`: the same mechanism in other units.
Model ScaledArm(double length, double mass, bool redundant) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  const double moment = mass * length * length;
  const BodyIndex a = builder.AddBody(Body("arm", 1.0 * mass, Vec3(0.3, 0, 0) * length,
                                           Vec3(0.01, 0.05, 0.05).asDiagonal() * moment));
  const BodyIndex b = builder.AddBody(Body("hand", 0.2 * mass, Vec3(0.2, 0, 0) * length,
                                           Vec3(0.002, 0.01, 0.01).asDiagonal() * moment));
  std::vector<const char*> names = {"shoulder", "elbow"};
  if (redundant) names.push_back("elbow_again");
  for (const char* name : names) {
    JointSpec spec;
    spec.name = name;
    spec.type = "revolute";
    const bool shoulder = std::string(name) == "shoulder";
    spec.bodies = {shoulder ? kWorld : a, shoulder ? a : b};
    spec.axis = Vec3(0, 0.6, 0.8);
    if (!shoulder) spec.X_PJ.col(3) = Vec3(0.6, 0, 0) * length;
    builder.AddJoint(registry.Create(spec));
  }
  builder.SetGravity(Vec3(0, 0, -9.81) * length);
  return std::move(builder).Build();
}

State ScaledArmState(const Model& model, double length) {
  State s(model);
  s.X(BodyIndex(1)).col(3) = Vec3(0.6, 0, 0) * length;
  return s;
}

struct Units {
  double length, mass;
};

class SingularityVerdict : public ::testing::TestWithParam<Units> {};

// Rows in metres and dimensionless rows sit side by side in S, and the bodies' inverse masses
// weigh them: only the equilibrated matrix gives a verdict that is the same in every unit system.
TEST_P(SingularityVerdict, IsTheSameInEveryUnitSystem) {
  const Units units = GetParam();
  const Model regular = ScaledArm(units.length, units.mass, false);
  Workspace ws(regular);
  const State s = ScaledArmState(regular, units.length);
  ASSERT_NO_THROW(CalcForwardDynamics(regular, s, &ws));
  // The same motion: the hand falls at g (times the length unit) at its centre of mass, so ẍ of
  // its origin scales with the length unit alone. Round-off relative to the solution's size.
  const Model reference = ScaledArm(1.0, 1.0, false);
  Workspace ws_reference(reference);
  CalcForwardDynamics(reference, ScaledArmState(reference, 1.0), &ws_reference);
  EXPECT_LE((ws.xddot.segment<3>(21) / units.length - ws_reference.xddot.segment<3>(21)).norm(),
            1e-9 * ws_reference.xddot.segment<3>(21).norm());

  // The redundant elbow is found, whole, in every unit system, and the arm moves as without it.
  const Model redundant = ScaledArm(units.length, units.mass, true);
  const State s_redundant = ScaledArmState(redundant, units.length);
  const RedundantRows rows = FindRedundantRows(redundant, s_redundant);
  ASSERT_EQ(rows.rows.size(), 5u);
  for (const RedundantRows::Entry& e : rows.rows) {
    EXPECT_EQ(redundant.joint(e.joint).name(), "elbow_again");
  }
  Workspace ws_redundant(redundant);
  CalcForwardDynamics(redundant, s_redundant, &ws_redundant);
  EXPECT_LE((ws_redundant.xddot - ws.xddot).lpNorm<Eigen::Infinity>(),
            1e-9 * ws.xddot.lpNorm<Eigen::Infinity>());
}

// The augmented path (a zero principal moment) decides on its own equilibrated matrix: a needle
// hinged about an axis across it is regular, a free needle (nothing holds its spin) is singular,
// in every unit system.
TEST_P(SingularityVerdict, OfTheAugmentedPathIsTheSameInEveryUnitSystem) {
  const Units units = GetParam();
  const Body needle("needle", 0.5 * units.mass, Vec3(0.4, 0, 0) * units.length,
                    Vec3(0.0, 0.02, 0.02).asDiagonal() * units.mass * units.length * units.length);
  {
    const Model free_needle = testing::SingleBody(needle);
    Workspace ws(free_needle);
    ASSERT_THAT(ws.solver_method(), HasSubstr("augmented"));
    EXPECT_THAT([&] { CalcForwardDynamics(free_needle, State(free_needle), &ws); },
                ThrowsMessage<NumericalError>(HasSubstr("body 'needle': the body has no inertia")));
  }
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  const BodyIndex b = builder.AddBody(needle);
  JointSpec spec;
  spec.name = "hinge";
  spec.type = "revolute";
  spec.bodies = {kWorld, b};
  spec.axis = Vec3(0, 0, 1);
  builder.AddJoint(registry.Create(spec));
  builder.SetGravity(Vec3(0, -9.81, 0) * units.length);
  const Model hinged = std::move(builder).Build();
  Workspace ws(hinged);
  ASSERT_THAT(ws.solver_method(), HasSubstr("augmented"));
  EXPECT_NO_THROW(CalcForwardDynamics(hinged, State(hinged), &ws));
}

INSTANTIATE_TEST_SUITE_P(MetresAndKilograms, SingularityVerdict,
                         ::testing::Values(Units{1.0, 1.0}, Units{1e3, 1e-6}, Units{1e-3, 1e6}));

// Redundancy is found in a large model too (3006 rows, a sparse QR): a chain of 1001 spherical
// joints whose last joint is doubled; the later one's three rows are the redundant ones.
TEST(TangentKktSolver, FindsTheRedundantJointInALargeModel) {
  ModelBuilder builder;
  BodyIndex parent = kWorld;
  const int n = 1001;
  for (int i = 0; i < n; ++i) {
    const BodyIndex b = builder.AddBody(
        Body("b" + std::to_string(i), 1.0, Vec3(0.5, 0, 0), Vec3(0.1, 0.2, 0.2).asDiagonal()));
    const Vec3 p_P = parent == kWorld ? Vec3::Zero() : Vec3(1.0, 0, 0);
    builder.AddJoint(testing::Spherical(i + 1 == n ? "last" : "s" + std::to_string(i), parent, b,
                                        p_P, Vec3::Zero()));
    if (i + 1 == n) builder.AddJoint(testing::Spherical("duplicate", parent, b, p_P, Vec3::Zero()));
    parent = b;
  }
  const Model model = std::move(builder).Build();
  ASSERT_GT(model.num_joint_rows(), 3000);
  State s(model);
  for (int i = 0; i < n; ++i) s.X(BodyIndex(i)).col(3) = Vec3(i, 0, 0);
  const RedundantRows redundant = FindRedundantRows(model, s);
  ASSERT_EQ(redundant.rows.size(), 3u);
  for (const RedundantRows::Entry& e : redundant.rows) {
    EXPECT_EQ(model.joint(e.joint).name(), "duplicate");
  }
}

// Refinement on the augmented path runs until the residual stops falling and reports where it
// stopped: at round-off of the equilibrated system, a backward error of a few ε per entry summed
// over a row (at most 2·6 + 5 entries per row here, 27 rows).
TEST(TangentKktSolver, AugmentedPathRefinesToRoundOffAndReportsTheResidual) {
  std::mt19937 rng(5);
  const Chain chain = MakeChain(rng);
  Workspace augmented(chain.model, MakeKktStructure(chain.model, ReducedSolve::kAugmented));
  Workspace schur(chain.model);
  for (int trial = 0; trial < 5; ++trial) {
    const State s = RandomChainState(chain, rng);
    CalcForwardDynamics(chain.model, s, &augmented);
    CalcForwardDynamics(chain.model, s, &schur);
    const double eps = std::numeric_limits<double>::epsilon();
    EXPECT_LE(augmented.last_relative_residual(), 27 * eps) << "trial " << trial;
    EXPECT_GE(augmented.last_refinement_steps(), 1);
    EXPECT_LE(augmented.last_refinement_steps(), 10);
    EXPECT_EQ(schur.last_relative_residual(), 0.0);
  }
}

// A configuration whose R is no rotation at all (here singular) is named by body, with the time,
// instead of producing NaN accelerations.
TEST(TangentKktSolver, NamesABodyWhoseRotationIsSingular) {
  const Model model = testing::HeavyTop();
  State s(model);
  s.t = 0.5;
  s.X(BodyIndex(0)).leftCols<3>().setZero();
  Workspace ws(model);
  EXPECT_THAT([&] { CalcForwardDynamics(model, s, &ws); },
              ThrowsMessage<NumericalError>(
                  AllOf(HasSubstr("t = 0.5"), HasSubstr("body 'top'"), HasSubstr("singular"))));
}

}  // namespace
}  // namespace orthodyn
