// The joint-space queries of Robot (io/include/orthodyn/io/robot.h) on every shared robot, fixed
// base and, for the legged ones, floating base: mass matrix, inverse dynamics, bias and gravity
// terms, centre of mass, link velocities and Jacobians (world-aligned and local), each against
// the independent joint-space reference (tests/testing/joint_space_reference.h, built from
// urdfdom's data, no library code) at random states; the Jacobians also against central
// differences of LinkPose.
//
// Tolerance. Every quantity is a sum of O(nv · nb) products of numbers of order one, evaluated
// by two unrelated algorithms (maximal-coordinate Jacobians and the engine's forward dynamics
// against Featherstone's CRBA/RNEA), so both are exact to a few hundred ε ≈ 1e-14 relative times
// the mass matrix's condition number where the forward dynamics enters (b = −M u̇₀); the
// acceptance bound is 1e-10 relative to the norm of the reference quantity. A reference quantity
// smaller than kZeroFloor (SI units) counts as zero: its error is measured against kZeroFloor.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <string>

#include "io/shared_robots.h"
#include "io/urdf_reference.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/math.h"
#include "orthodyn/io/robot.h"
#include "orthodyn/io/urdf_coordinates.h"

namespace orthodyn {
namespace {

using testing::kRobots;
using testing::ReadText;

constexpr double kTolerance = 1e-10;
constexpr double kZeroFloor = 1e-6;
constexpr int kStates = 12;
const Vec3 kGravity(0.0, 0.0, -9.81);

double Error(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want) {
  return (got - want).norm() / std::max(want.norm(), kZeroFloor);
}

struct RobotCase {
  const char* file;
  bool floating;
};

void PrintTo(const RobotCase& c, std::ostream* os) {
  *os << c.file << (c.floating ? " (floating base)" : " (fixed base)");
}

std::string CaseName(const ::testing::TestParamInfo<RobotCase>& info) {
  std::string name = info.param.file;
  name = name.substr(0, name.find('.'));
  return name + (info.param.floating ? "_floating" : "_fixed");
}

// The reference's view of one random state, and the map between its velocities and the robot's
// u: v_ref = T u, v̇_ref = T u̇ + Ṫ u. T is the mimic coupling on the joints and, for a floating
// base, (ω_body, ν_body) = (Rᵀ ω, Rᵀ ṗ) on the base; Ṫ u = (0, −Rᵀ (ω × ṗ), 0).
struct Sample {
  Eigen::VectorXd w, wdot;  // the robot's q, v
  BasePose pose;
  BaseTwist twist;
  Eigen::VectorXd q_ref, v_ref, Tdot_u;
  Eigen::MatrixXd T;
};

class RobotQueries : public ::testing::TestWithParam<RobotCase> {
 protected:
  void SetUp() override {
    ORTHODYN_REQUIRE_SHARED_ROBOTS();
    RobotOptions options;
    options.urdf.floating_base = GetParam().floating;
    robot_ = std::make_unique<Robot>(Robot::FromUrdfFile(kRobots / GetParam().file, options));
    ASSERT_EQ(robot_->floating_base(), GetParam().floating);
    urdf_ = urdf::parseURDF(ReadText(kRobots / GetParam().file));
    ASSERT_TRUE(urdf_);
    ref_ = testing::BuildUrdfReference(*urdf_, GetParam().floating);
    tree_ = std::make_unique<testing::ReferenceTree>(ref_.joints, ref_.bodies, kGravity);
    base_ = GetParam().floating ? 6 : 0;
    ASSERT_EQ(robot_->num_dofs(), base_ + robot_->num_velocities());
  }

  int RefVelocity(const std::string& joint) const {
    return tree_->velocity_offset(ref_.joint_of.at(joint));
  }

  // Joint positions inside the limits (else in [−π, π]), velocities in [−2, 2], the base anywhere
  // within 0.5 m and 1.5 rad of the origin.
  Sample Draw(std::mt19937* rng) const {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const int nw = robot_->num_velocities(), nu = robot_->num_dofs();
    Sample s;
    // URDF coupling w → reference velocities, and the positions' offsets, from urdfdom's <mimic>
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(tree_->nv(), nw);
    Eigen::VectorXd shift = Eigen::VectorXd::Zero(tree_->nq());
    for (int k = 0; k < nw; ++k)
      C(RefVelocity(robot_->joint_names()[static_cast<size_t>(k)]), k) = 1;
    int mimics = 0;
    for (const auto& [name, joint] : urdf_->joints_) mimics += joint->mimic != nullptr;
    for (int pass = 0; pass <= mimics; ++pass) {
      for (const auto& [name, joint] : urdf_->joints_) {
        if (!joint->mimic) continue;
        const int f = RefVelocity(name), l = RefVelocity(joint->mimic->joint_name);
        C.row(f) = joint->mimic->multiplier * C.row(l);
        shift(f) = joint->mimic->multiplier * shift(l) + joint->mimic->offset;
      }
    }
    s.w.resize(nw);
    s.wdot.resize(nw);
    for (int k = 0; k < nw; ++k) {
      const auto [lo, hi] = ref_.limits[static_cast<size_t>(
          ref_.joint_of.at(robot_->joint_names()[static_cast<size_t>(k)]))];
      s.w(k) = hi > lo ? lo + (hi - lo) * unit(*rng) : -M_PI + 2.0 * M_PI * unit(*rng);
      s.wdot(k) = -2.0 + 4.0 * unit(*rng);
    }
    // the reference has no positions before the joints' for a fixed base (the root is a weld)
    s.q_ref = Eigen::VectorXd::Zero(tree_->nq());
    s.v_ref = Eigen::VectorXd::Zero(tree_->nv());
    s.T = Eigen::MatrixXd::Zero(tree_->nv(), nu);
    s.T.rightCols(nw) = C;
    s.Tdot_u = Eigen::VectorXd::Zero(tree_->nv());
    for (int i = 0; i < base_; ++i) {
      s.q_ref(i) = (i < 3 ? 0.5 : 1.5) * (2.0 * unit(*rng) - 1.0);
      s.v_ref(i) = 2.0 * (2.0 * unit(*rng) - 1.0);
    }
    s.q_ref += C * s.w + shift;
    s.v_ref += C * s.wdot;
    if (base_ > 0) {
      tree_->BodyPose(s.q_ref, 0, &s.pose.R, &s.pose.p);
      tree_->BodyVelocity(s.q_ref, s.v_ref, 0, &s.twist.omega, &s.twist.v);
      s.T.block<3, 3>(0, 0) = s.pose.R.transpose();
      s.T.block<3, 3>(3, 3) = s.pose.R.transpose();
      s.Tdot_u.segment<3>(3) = -s.pose.R.transpose() * s.twist.omega.cross(s.twist.v);
    }
    return s;
  }

  void Place(const Sample& s) {
    if (base_ > 0) {
      robot_->SetState(s.w, s.wdot, s.pose, s.twist);
    } else {
      robot_->SetState(s.w, s.wdot);
    }
  }

  Eigen::VectorXd U(const Sample& s) const {
    Eigen::VectorXd u(robot_->num_dofs());
    if (base_ > 0) u << s.twist.omega, s.twist.v, s.wdot;
    if (base_ == 0) u = s.wdot;
    return u;
  }

  std::unique_ptr<Robot> robot_;
  urdf::ModelInterfaceSharedPtr urdf_;
  testing::UrdfReference ref_;
  std::unique_ptr<testing::ReferenceTree> tree_;
  int base_ = 0;
};

TEST_P(RobotQueries, MatchTheJointSpaceReference) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> accel(-3.0, 3.0);
  std::map<std::string, double> worst;
  auto record = [&](const std::string& what, double err, int trial) {
    worst[what] = std::max(worst[what], err);
    EXPECT_LE(err, kTolerance) << what << ", state " << trial;
  };
  double min_eigenvalue = INFINITY, max_condition = 0.0;
  int merged_frames = 0;
  for (int trial = 0; trial < kStates; ++trial) {
    const Sample s = Draw(&rng);
    Place(s);
    // angles are continuous: q comes back as set, even where limits span more than a turn
    for (int k = 0; k < robot_->num_positions(); ++k) {
      ASSERT_LE(std::abs(robot_->q()(k) - s.w(k)), 1e-12 * (1.0 + std::abs(s.w(k)))) << k;
    }
    ASSERT_LE((robot_->v() - s.wdot).norm(), 1e-12);
    const int nu = robot_->num_dofs();
    const Eigen::VectorXd u = U(s);

    // mass matrix: symmetric (exactly: the robot symmetrizes) and positive definite
    const Eigen::MatrixXd M = robot_->MassMatrix();
    const Eigen::MatrixXd M_ref = s.T.transpose() * tree_->MassMatrix(s.q_ref) * s.T;
    record("M", Error(M, M_ref), trial);
    EXPECT_EQ(M, M.transpose());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
    EXPECT_GT(eig.eigenvalues()(0), 0.0) << "state " << trial;
    min_eigenvalue = std::min(min_eigenvalue, eig.eigenvalues()(0));
    max_condition = std::max(max_condition, eig.eigenvalues()(nu - 1) / eig.eigenvalues()(0));
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(M).info(), Eigen::Success);

    // inverse dynamics, bias (u̇ = 0) and gravity (u = 0, u̇ = 0), without damping
    Eigen::VectorXd udot(nu);
    for (int k = 0; k < nu; ++k) udot(k) = accel(rng);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(tree_->nv());
    record("InverseDynamics",
           Error(robot_->InverseDynamics(udot),
                 s.T.transpose() * tree_->InverseDynamics(s.q_ref, s.v_ref, s.T * udot + s.Tdot_u)),
           trial);
    record("BiasTerm",
           Error(robot_->BiasTerm(),
                 s.T.transpose() * tree_->InverseDynamics(s.q_ref, s.v_ref, s.Tdot_u)),
           trial);
    record(
        "GravityTerm",
        Error(robot_->GravityTerm(), s.T.transpose() * tree_->InverseDynamics(s.q_ref, zero, zero)),
        trial);

    // centre of mass of the whole robot, the links welded to the world included
    double mass_ref;
    Vec3 c_ref, cdot_ref;
    tree_->CenterOfMass(s.q_ref, s.v_ref, /*moving_only=*/false, &mass_ref, &c_ref, &cdot_ref);
    record("mass", std::abs(robot_->mass() - mass_ref) / mass_ref, trial);
    record("CenterOfMass", Error(robot_->CenterOfMass(), c_ref), trial);
    record("CenterOfMassVelocity", Error(robot_->CenterOfMassVelocity(), cdot_ref), trial);

    // every link, merged ones included: velocity and Jacobian, world-aligned and local
    merged_frames = 0;
    for (size_t i = 0; i < ref_.links.size(); ++i) {
      const std::string& link = ref_.links[i];
      SCOPED_TRACE(link);
      const UrdfFrame* frame = robot_->info().FindFrame(link);
      ASSERT_NE(frame, nullptr);
      merged_frames += !frame->X_BF.isIdentity(0.0) || frame->body == kWorld;
      Mat3 R_WF;
      Vec3 p_WF, omega, pdot;
      tree_->BodyPose(s.q_ref, static_cast<int>(i), &R_WF, &p_WF);
      tree_->BodyVelocity(s.q_ref, s.v_ref, static_cast<int>(i), &omega, &pdot);
      Eigen::MatrixXd J_ref = tree_->BodyJacobian(s.q_ref, static_cast<int>(i)) * s.T;
      Vec6 V_ref;
      V_ref << omega, pdot;
      const SpatialVelocity V = robot_->LinkVelocity(link);
      record("LinkVelocity world", Error((Vec6() << V.omega, V.v).finished(), V_ref), trial);
      record("LinkJacobian world", Error(robot_->LinkJacobian(link), J_ref), trial);
      record("J u = V", Error(J_ref * u, V_ref), trial);  // the reference against itself
      Eigen::Matrix<double, 6, 6> to_local = Eigen::Matrix<double, 6, 6>::Zero();
      to_local.topLeftCorner<3, 3>() = to_local.bottomRightCorner<3, 3>() = R_WF.transpose();
      const SpatialVelocity V_local = robot_->LinkVelocity(link, VelocityFrame::kBodyAxes);
      record("LinkVelocity local",
             Error((Vec6() << V_local.omega, V_local.v).finished(), to_local * V_ref), trial);
      record("LinkJacobian local",
             Error(robot_->LinkJacobian(link, VelocityFrame::kBodyAxes), to_local * J_ref), trial);
    }
  }
  std::cout << "  " << GetParam().file << (GetParam().floating ? " (floating base)" : "") << ": "
            << robot_->num_dofs() << " dofs, " << ref_.links.size() << " links (" << merged_frames
            << " merged or welded to the world), " << kStates << " states; M: smallest eigenvalue "
            << min_eigenvalue << ", condition " << max_condition << "; largest relative errors:";
  for (const auto& [what, err] : worst) std::cout << " " << what << " " << err << ";";
  std::cout << "\n";
}

// J u against central differences of LinkPose along the motion: q ± h v (q̇ = v for URDF joints),
// the base at exp(±h j(ω)) R, p ± h ṗ. With h = 1e-5 the truncation error is h²/6 times the third
// derivative of the pose, ≲ 1e-10 · ‖u‖³ · (1 m) ≈ 3e-9 here, and the rounding error
// ε · 2 m / h ≈ 4e-11: the tolerance 1e-7 leaves a factor 30.
TEST_P(RobotQueries, JacobianMatchesFiniteDifferencesOfLinkPose) {
  constexpr double h = 1e-5, tolerance = 1e-7;
  std::mt19937 rng(3);
  double worst = 0.0;
  for (int trial = 0; trial < 4; ++trial) {
    const Sample s = Draw(&rng);
    Place(s);
    const Eigen::VectorXd u = U(s);
    std::map<std::string, Vec6> Ju;
    for (const UrdfFrame& frame : robot_->info().frames)
      Ju[frame.name] = robot_->LinkJacobian(frame.name) * u;
    std::map<std::string, Mat34> plus, minus;
    for (const double sign : {1.0, -1.0}) {
      Sample moved = s;
      moved.w = s.w + sign * h * s.wdot;
      moved.pose.R = ExpSkew(sign * h * s.twist.omega) * s.pose.R;
      moved.pose.p = s.pose.p + sign * h * s.twist.v;
      Place(moved);
      for (const UrdfFrame& frame : robot_->info().frames) {
        (sign > 0 ? plus : minus)[frame.name] = robot_->LinkPose(frame.name);
      }
    }
    for (const UrdfFrame& frame : robot_->info().frames) {
      const Mat34& P = plus[frame.name];
      const Mat34& N = minus[frame.name];
      const Mat3 R = 0.5 * (P.leftCols<3>() + N.leftCols<3>());
      Vec6 fd;
      fd << Vee((P.leftCols<3>() - N.leftCols<3>()) / (2.0 * h) * R.transpose()),
          (P.col(3) - N.col(3)) / (2.0 * h);
      const double err = (fd - Ju[frame.name]).norm();
      worst = std::max(worst, err);
      EXPECT_LE(err, tolerance) << frame.name << ", state " << trial;
    }
  }
  std::cout << "  " << GetParam().file << (GetParam().floating ? " (floating base)" : "")
            << ": largest |J u − central difference of LinkPose| over 4 states: " << worst
            << " (h = 1e-5)\n";
}

INSTANTIATE_TEST_SUITE_P(
    SharedRobots, RobotQueries,
    ::testing::Values(RobotCase{"anymal.urdf", false}, RobotCase{"double_pendulum.urdf", false},
                      RobotCase{"kinova.urdf", false}, RobotCase{"panda.urdf", false},
                      RobotCase{"simple_humanoid.urdf", false}, RobotCase{"solo12.urdf", false},
                      RobotCase{"ur5_robot.urdf", false}, RobotCase{"z1.urdf", false},
                      RobotCase{"anymal.urdf", true}, RobotCase{"simple_humanoid.urdf", true},
                      RobotCase{"solo12.urdf", true}),
    CaseName);

// The queries' contracts that do not need a reference: sizes, errors, the cached q and v after a
// step, the time SetState takes, and that InverseDynamics inverts ForwardDynamics with the damping
// added back (τ = M q̈ + b − τ_damping ⇔ q̈ = ForwardDynamics(τ)).
TEST(RobotQueriesContract, SizesErrorsAndConsistencyWithForwardDynamics) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  Robot robot = Robot::FromUrdfFile(kRobots / "z1.urdf");  // z1 has joint damping
  const int n = robot.num_velocities();
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, -0.4, 0.5);
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(n, 1.0, -1.0);
  robot.SetState(q, v, 2.5);
  EXPECT_EQ(robot.time(), 2.5);
  const Eigen::VectorXd tau = Eigen::VectorXd::LinSpaced(n, 3.0, -2.0);
  const Eigen::VectorXd qdd = robot.ForwardDynamics(q, v, tau);
  // the dampers' efforts −d v, from the same URDF read by urdfdom
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(ReadText(kRobots / "z1.urdf"));
  Eigen::VectorXd damping = Eigen::VectorXd::Zero(n);
  double largest_damping = 0.0;
  for (int k = 0; k < n; ++k) {
    const auto joint = urdf->getJoint(robot.joint_names()[static_cast<size_t>(k)]);
    if (joint->dynamics) damping(k) = -joint->dynamics->damping * v(k);
    largest_damping = std::max(largest_damping, std::abs(damping(k)));
  }
  ASSERT_GT(largest_damping, 0.0) << "z1 was expected to have joint damping";
  const Eigen::VectorXd tau_back = robot.InverseDynamics(qdd) - damping;
  EXPECT_LE((tau_back - tau).norm(), kTolerance * tau.norm());
  std::cout << "  z1: |InverseDynamics(ForwardDynamics(tau)) - damping - tau| / |tau| = "
            << (tau_back - tau).norm() / tau.norm() << "\n";
  EXPECT_THROW(robot.InverseDynamics(Eigen::VectorXd::Zero(n + 1)), std::invalid_argument);
  EXPECT_THROW(robot.LinkJacobian("no_such_link"), std::out_of_range);
  EXPECT_THROW(robot.LinkVelocity("no_such_link"), std::out_of_range);
  // q() and v() follow Step; the queries are recomputed at the new state
  const Eigen::MatrixXd M0 = robot.MassMatrix();
  robot.Step(1e-3);
  EXPECT_NEAR(robot.time(), 2.5 + 1e-3, 1e-15);
  const JointSpace space(robot.model());
  const UrdfJointMap map(robot.info(), robot.model(), space);
  Eigen::VectorXd q_space, v_space;
  space.GetPositions(robot.state(), &q_space);
  space.GetVelocities(robot.state(), &v_space);
  EXPECT_GT((robot.q() - q).norm(), 0.0);
  EXPECT_EQ(robot.q(), map.FromSpacePositions(q_space));
  EXPECT_EQ(robot.v(), map.FromSpaceVelocities(v_space));
  EXPECT_NE(robot.MassMatrix(), M0);
}

}  // namespace
}  // namespace orthodyn
