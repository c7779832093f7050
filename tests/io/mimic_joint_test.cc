// URDF <mimic> as a CoordinateCoupling (joints/coordinate_coupling.h): the row q_f − m q_l − o, its
// Jacobian and γ from the joints' velocity maps, and the dynamics of coupled URDFs against the
// reference's reduced dynamics (v = C w).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>

#include "io/urdf_reference.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/io/urdf_coordinates.h"
#include "orthodyn/io/urdf_loader.h"
#include "orthodyn/joints/coordinate_coupling.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/joint_inputs.h"

namespace orthodyn {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const JointRegistry& Registry() {
  static const JointRegistry registry = JointRegistry::WithBuiltins();
  return registry;
}

// Two hinges on separate chains coupled with m = −1.5, o = 0.2 (a 4-body coupling: world, c, a,
// b), and two slides on one body coupled with m = 1 (a 3-body coupling, the gripper's case).
const char* kMimics = R"(
<robot name="mimics">
  <link name="base"/>
  <link name="a"><inertial><origin xyz="0.2 0 0" rpy="0.1 0 0"/><mass value="1"/>
    <inertia ixx="0.02" iyy="0.03" izz="0.04" ixy="0.001" ixz="0" iyz="0"/></inertial></link>
  <link name="b"><inertial><origin xyz="0.1 0.05 0"/><mass value="0.7"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.015" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="c"><inertial><origin xyz="0 0 -0.2"/><mass value="0.5"/>
    <inertia ixx="0.01" iyy="0.012" izz="0.008" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="d"><inertial><mass value="0.1"/>
    <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="e"><inertial><mass value="0.1"/>
    <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.3" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><dynamics damping="0.1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="5" velocity="3"/></joint>
  <joint name="j3" type="continuous"><parent link="base"/><child link="c"/>
    <origin xyz="0 0.5 0"/><axis xyz="1 0 0"/><mimic joint="j2" multiplier="-1.5" offset="0.2"/>
    <dynamics damping="0.05"/></joint>
  <joint name="s1" type="prismatic"><parent link="b"/><child link="d"/>
    <origin xyz="0.1 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="10" velocity="1"/></joint>
  <joint name="s2" type="prismatic"><parent link="b"/><child link="e"/>
    <origin xyz="0.1 0 0"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="10" velocity="1"/>
    <mimic joint="s1"/></joint>
</robot>)";

TEST(UrdfMimic, BodiesAreTheUnionOfTheTwoJoints) {
  const UrdfModel robot = LoadUrdfString(kMimics, Registry(), {}, "mimics.urdf");
  ASSERT_EQ(robot.mimics.size(), 2u);
  const auto& m1 =
      dynamic_cast<const CoordinateCoupling&>(robot.model.joint(robot.mimics[0].coupling));
  const auto& m2 =
      dynamic_cast<const CoordinateCoupling&>(robot.model.joint(robot.mimics[1].coupling));
  EXPECT_EQ(m1.name(), "j3.mimic");
  EXPECT_EQ(m1.num_bodies(), 4);  // world, c (follower), a, b (leader)
  EXPECT_EQ(m1.bodies()[0], kWorld);
  EXPECT_EQ(m2.num_bodies(), 3);  // b, e (follower), d (leader)
  EXPECT_DOUBLE_EQ(m1.ratio(), -1.5);
  EXPECT_DOUBLE_EQ(m1.offset(), 0.2);
  EXPECT_EQ(m1.follower().name(), "j3");
  EXPECT_EQ(m1.leader().name(), "j2");
  EXPECT_EQ(m1.spec().source, "mimics.urdf:18");  // the follower j3's <joint> line
  EXPECT_FALSE(m1.is_quadratic());
  EXPECT_EQ(robot.joint_names, (std::vector<std::string>{"j1", "j2", "s1"}));
}

// At states that satisfy the joints but not the coupling: Φ = q_f − m q_l − o, G ẋ = v_f − m v_l,
// and along a trajectory with constant joint velocities, G ẍ = γ (ẍ by central differences).
TEST(UrdfMimic, ResidualJacobianAndGammaOffTheCoupling) {
  const UrdfModel robot = LoadUrdfString(kMimics, Registry(), {}, "mimics.urdf");
  const JointSpace space(robot.model);
  const JointIndex coupling_index = robot.mimics[0].coupling;
  const Joint& coupling = robot.model.joint(coupling_index);
  const int qf = space.position_offset(robot.mimics[0].follower_joint);
  const int ql = space.position_offset(robot.mimics[0].leader_joint);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = space.num_positions();
  auto place = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    State s(robot.model);
    space.SetState(q, v, &s);
    return s;
  };
  auto block = [&](const State& s, auto&& f) {
    JointInputs inputs(robot.model);
    inputs.Bind(s.x, &s.xdot, 0.0);
    return f(inputs.input(coupling_index.value()));
  };
  auto stacked = [&](const Eigen::VectorXd& all) {
    // this joint's bodies' entries of a 12 nb vector; the world's are zero
    Eigen::VectorXd out = Eigen::VectorXd::Zero(kBodyCoords * coupling.num_bodies());
    for (int k = 0; k < coupling.num_bodies(); ++k) {
      const BodyIndex b = coupling.bodies()[static_cast<size_t>(k)];
      if (b != kWorld)
        out.segment<kBodyCoords>(kBodyCoords * k) =
            all.segment<kBodyCoords>(kBodyCoords * b.value());
    }
    return out;
  };
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q(n), v(n);
    for (int i = 0; i < n; ++i) {
      q(i) = 0.02 + 0.015 * u(rng) + (i == qf || i == ql ? u(rng) : 0.0);
      v(i) = u(rng);
    }
    const State s = place(q, v);
    const double phi = block(s, [&](const JointInput& in) {
      Eigen::VectorXd r(1);
      coupling.CalcResidual(in, r);
      return r(0);
    });
    EXPECT_NEAR(phi, q(qf) + 1.5 * q(ql) - 0.2, 1e-12);
    const Eigen::MatrixXd G = block(s, [&](const JointInput& in) {
      Eigen::MatrixXd g(1, kBodyCoords * coupling.num_bodies());
      coupling.CalcJacobian(in, g);
      return g;
    });
    const int vf = space.velocity_offset(robot.mimics[0].follower_joint);
    const int vl = space.velocity_offset(robot.mimics[0].leader_joint);
    EXPECT_NEAR((G * stacked(s.xdot))(0), v(vf) + 1.5 * v(vl), 1e-12);
    const double gamma = block(s, [&](const JointInput& in) {
      Eigen::VectorXd g(1);
      coupling.CalcGamma(in, g);
      return g(0);
    });
    const double h = 1e-5;
    const State sp = place(q + h * v, v), sm = place(q - h * v, v);
    const Eigen::VectorXd xddot = (sp.xdot - sm.xdot) / (2 * h);
    EXPECT_NEAR((G * stacked(xddot))(0), gamma, 1e-7 * (1.0 + std::abs(gamma)));
    // The coupling's Hessian is Joint's default, differences of G: along an admissible motion
    // ẋᵀ H ẋ = ẋᵀ ∇²Φ ẋ = −γ (μ = 1), against the γ of the joints' closed forms.
    const Eigen::MatrixXd H = block(s, [&](const JointInput& in) {
      Eigen::MatrixXd hessian = Eigen::MatrixXd::Zero(G.cols(), G.cols());
      coupling.AddHessianContraction(in, Eigen::VectorXd::Ones(1), hessian);
      return hessian;
    });
    const Eigen::VectorXd xdot = stacked(s.xdot);
    EXPECT_NEAR(xdot.dot(H * xdot), -gamma, 1e-7 * (1.0 + std::abs(gamma)));
  }
}

TEST(UrdfMimic, CoupledDynamicsMatchTheReducedReference) {
  UrdfOptions options;
  options.gravity = Vec3(0.3, -0.2, -9.81);  // sideways too, so that no term cancels by symmetry
  const UrdfModel robot = LoadUrdfString(kMimics, Registry(), options, "mimics.urdf");
  const testing::ReferenceComparison c = testing::CompareWithUrdfReference(
      robot, kMimics, options.gravity, /*trials=*/20, /*seed=*/7, /*tolerance=*/1e-9);
  EXPECT_EQ(c.mimics, 2);
  std::cout << "  mimics: largest relative error of v-dot " << c.worst_vdot << "\n";
}

TEST(CoordinateCoupling, RejectsWhatItCannotCouple) {
  ModelBuilder builder;
  const Mat3 J = Vec3(0.1, 0.2, 0.3).asDiagonal();
  const BodyIndex a = builder.AddBody(Body("a", 1.0, Vec3::Zero(), J));
  const BodyIndex b = builder.AddBody(Body("b", 1.0, Vec3::Zero(), J));
  JointSpec hinge;
  hinge.name = "h";
  hinge.type = "revolute";
  hinge.bodies = {kWorld, a};
  builder.AddJoint(Registry().Create(hinge));
  JointSpec ball = hinge;
  ball.name = "ball";
  ball.type = "spherical";
  ball.bodies = {kWorld, b};
  builder.AddJoint(Registry().Create(ball));
  auto coupling = [&](std::map<std::string, std::string> attributes) {
    JointSpec spec;
    spec.name = "m";
    spec.type = "coupling";
    spec.source = "x.urdf:7";
    spec.attributes = std::move(attributes);
    return Registry().Create(spec, builder);
  };
  EXPECT_THAT(
      [&] {
        coupling({{"follower", "ball"}, {"leader", "h"}});
      },
      ThrowsMessage<ModelError>(
          HasSubstr("x.urdf:7: joint 'm': the follower joint 'ball' (spherical): its "
                    "velocities are not the rates of its positions")));
  EXPECT_THAT(
      [&] {
        coupling({{"follower", "h"}, {"leader", "h"}});
      },
      ThrowsMessage<ModelError>(HasSubstr("couples coordinate 0 of joint 'h' to itself")));
  EXPECT_THAT(
      [&] {
        coupling({{"follower", "h"}, {"leader", "nope"}});
      },
      ThrowsMessage<ModelError>(
          HasSubstr("x.urdf:7: joint 'm': leader 'nope' is not a joint of the model")));
  EXPECT_THAT(
      [&] {
        coupling({{"follower", "h"}});
      },
      ThrowsMessage<ModelError>(HasSubstr("missing attribute 'leader'")));
  EXPECT_THAT(
      [&] {
        coupling({{"follower", "h"}, {"leader", "ball"}, {"ratio", "1.5x"}});
      },
      ThrowsMessage<ModelError>(
          HasSubstr("x.urdf:7: joint 'm': attribute 'ratio' = '1.5x': not a number")));
  EXPECT_THAT(
      [&] {
        coupling({{"follower", "h"}, {"leader", "ball"}, {"offset", "nan"}});
      },
      ThrowsMessage<ModelError>(HasSubstr("attribute 'offset' = 'nan': not finite")));
  EXPECT_THAT(
      [&] {
        coupling({{"follower", "h"}, {"leader", "h"}, {"leader_coordinate", "1"}});
      },
      ThrowsMessage<ModelError>(HasSubstr("has 1 positions; coordinate 1 does not exist")));
}

}  // namespace
}  // namespace orthodyn
