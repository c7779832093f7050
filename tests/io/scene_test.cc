// The scene file (io/include/orthodyn/io/scene.h): a scene built from bodies and joints against the
// same mechanism from URDF, an included robot with a pose, a loop closure, a spring, the initial
// state, the settings, and the error contract (file:line: element: problem).

#include "orthodyn/io/scene.h"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "io/shared_robots.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/io/urdf_loader.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/integrator.h"
#include "orthodyn/solvers/workspace.h"
#include "testing/constraint_residuals.h"

namespace orthodyn {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

Scene Load(const std::string& xml, const std::filesystem::path& base = {}) {
  JointRegistry registry = JointRegistry::WithBuiltins();
  return LoadSceneString(xml, registry, "test.xml", base);
}

void ExpectError(const std::string& xml, const std::string& start, const std::string& part = "");

Mat34 Compose(const Mat34& X_AB, const Mat34& X_BC) {
  Mat34 X_AC;
  X_AC.leftCols<3>() = X_AB.leftCols<3>() * X_BC.leftCols<3>();
  X_AC.col(3) = X_AB.leftCols<3>() * X_BC.col(3) + X_AB.col(3);
  return X_AC;
}

// A pendulum whose hinge is tilted (rpy) and offset, with an off-centre, non-diagonal inertia:
// every part of the joint frame and of the inertia enters the dynamics.
const char* const kPendulumUrdf = R"(<robot name='pendulum'>
  <link name='base'/>
  <joint name='hinge' type='continuous'>
    <parent link='base'/><child link='arm'/>
    <origin xyz='0.1 0.2 1.0' rpy='0.3 -0.2 0.5'/>
    <axis xyz='0 1 0'/>
  </joint>
  <link name='arm'>
    <inertial>
      <origin xyz='0.05 0 -0.5' rpy='0 0 0'/>
      <mass value='2.0'/>
      <inertia ixx='0.2' iyy='0.25' izz='0.1' ixy='0.01' ixz='-0.02' iyz='0.03'/>
    </inertial>
  </link>
</robot>)";

const char* const kPendulumScene = R"(<scene name='pendulum'>
  <gravity xyz='0 0 -9.81'/>
  <body name='arm' mass='2.0'>
    <inertia com='0.05 0 -0.5' ixx='0.2' iyy='0.25' izz='0.1' ixy='0.01' ixz='-0.02' iyz='0.03'/>
  </body>
  <joint name='hinge' type='revolute' parent='world' child='arm' axis='0 1 0'>
    <parent_frame xyz='0.1 0.2 1.0' rpy='0.3 -0.2 0.5'/>
  </joint>
  <state><joint name='hinge' q='0.7' v='-1.3'/></state>
  <integrator name='generalized-alpha' h='0.002' rho_infinity='0.8'/>
  <duration value='2.5'/>
  <output bodies='arm' joints='hinge' multipliers='hinge arm'/>
</scene>)";

// The same pendulum from both files has the same bodies at the same state, so forward dynamics
// solves the same equations. The only differences are round-off: urdfdom turns rpy into a
// quaternion and back, the scene uses RotationFromRpy, a few ε apart; the one-body KKT system is
// well conditioned (cond ≈ 1e2 on unit-sized numbers), so ẍ (|ẍ| ≈ 10) agrees to 1e2 · 10 ε
// ≈ 2e-13; 1e-12 leaves a factor 5.
TEST(Scene, PendulumFromBodiesAndJointsMatchesTheUrdf) {
  const Scene scene = Load(kPendulumScene);
  const JointRegistry registry = JointRegistry::WithBuiltins();
  const UrdfModel urdf = LoadUrdfString(kPendulumUrdf, registry, {}, "pendulum.urdf");
  ASSERT_EQ(scene.model.num_bodies(), 1);
  ASSERT_EQ(urdf.model.num_bodies(), 1);
  State s(urdf.model);
  const JointSpace space(urdf.model);
  space.SetState(Eigen::VectorXd::Constant(1, 0.7), Eigen::VectorXd::Constant(1, -1.3), &s);
  EXPECT_LT((scene.state.x - s.x).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((scene.state.xdot - s.xdot).cwiseAbs().maxCoeff(), 1e-14);

  Workspace ws_scene(scene.model), ws_urdf(urdf.model);
  CalcForwardDynamics(scene.model, scene.state, &ws_scene);
  CalcForwardDynamics(urdf.model, s, &ws_urdf);
  const double scale = ws_urdf.xddot.cwiseAbs().maxCoeff();
  EXPECT_GT(scale, 1.0);
  const double error = (ws_scene.xddot - ws_urdf.xddot).cwiseAbs().maxCoeff();
  std::printf("pendulum: max |ẍ_scene − ẍ_urdf| = %.3g (|ẍ| = %.3g)\n", error, scale);
  EXPECT_LT(error, 1e-12 * scale);

  EXPECT_EQ(scene.name, "pendulum");
  EXPECT_EQ(scene.integrator.name, "generalized-alpha");
  EXPECT_EQ(scene.integrator.h, 0.002);
  EXPECT_EQ(scene.integrator.rho_infinity, 0.8);
  EXPECT_EQ(scene.duration, 2.5);
  ASSERT_EQ(scene.output.bodies.size(), 1u);
  ASSERT_EQ(scene.output.joints.size(), 1u);
  EXPECT_EQ(scene.output.joint_multipliers.size(), 1u);
  EXPECT_EQ(scene.output.body_multipliers.size(), 1u);
}

// A fixed base (UR5) and a floating base (Solo12) placed by the include's pose: every body of the
// scene is the URDF's body at the same joint coordinates, moved by the pose. Each pose is a
// product of at most a dozen rotations of unit-sized numbers: agreement to 1e-13 (a few hundred ε).
TEST(Scene, IncludedRobotIsPlacedByThePose) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const JointRegistry registry = JointRegistry::WithBuiltins();
  Mat34 P;
  P.leftCols<3>() = RotationFromRpy(Vec3(0.2, -0.4, 1.1));
  P.col(3) = Vec3(0.4, -1.2, 0.75);
  for (const bool floating : {false, true}) {
    const std::string file = floating ? "solo12.urdf" : "ur5_robot.urdf";
    SCOPED_TRACE(file);
    UrdfOptions options;
    options.floating_base = floating;
    const UrdfModel urdf = LoadUrdfFile(testing::kRobots / file, registry, options);
    ASSERT_EQ(urdf.free_bodies.size(), floating ? 1u : 0u);
    const JointSpace space(urdf.model, JointSpaceOptions{true});
    Eigen::VectorXd q(space.num_positions());
    ASSERT_EQ(static_cast<size_t>(q.size()), urdf.joint_names.size());
    std::string state = "<state>";
    for (size_t k = 0; k < urdf.joint_names.size(); ++k) {
      // 0.125 · k − 0.5: exact in decimal and binary, so both files start from the same q
      q(static_cast<Eigen::Index>(k)) = 0.125 * static_cast<double>(k) - 0.5;
      state += fmt::format("<joint name='{}' q='{}'/>", urdf.joint_names[k],
                           q(static_cast<Eigen::Index>(k)));
    }
    state += "</state>";
    // the include path is resolved against the base directory
    const Scene scene = Load(fmt::format("<scene>\n<include urdf='{}' xyz='0.4 -1.2 0.75' "
                                         "rpy='0.2 -0.4 1.1' floating_base='{}'/>\n{}</scene>",
                                         file, floating, state),
                             testing::kRobots);
    ASSERT_EQ(scene.model.num_bodies(), urdf.model.num_bodies());
    ASSERT_EQ(scene.urdfs.size(), 1u);
    EXPECT_EQ(scene.urdfs[0].free_bodies.size(), urdf.free_bodies.size());
    State s(urdf.model);
    space.SetState(q, Eigen::VectorXd::Zero(q.size()), &s);
    double error = 0.0;
    for (int b = 0; b < urdf.model.num_bodies(); ++b) {
      const Mat34 expected = Compose(P, s.X(BodyIndex(b)));
      error = std::max(error, (scene.state.X(BodyIndex(b)) - expected).cwiseAbs().maxCoeff());
    }
    std::printf("%s: max |X_scene − P X_urdf| = %.3g over %d bodies\n", file.c_str(), error,
                urdf.model.num_bodies());
    EXPECT_LT(error, 1e-13);
  }
}

// A four-bar: two cranks hinged to the ground, their tips joined by a rod (a distance joint, the
// closing joint between bodies that already have a tree path). In the parallelogram both cranks
// turn alike, so q1 = q2 and v1 = v2 close the loop exactly; the initial state satisfies every
// constraint to round-off, and RATTLE keeps it there (ExpectConstraintsHoldEveryStep: 1e-12 of
// the scale every step).
TEST(Scene, FourBarLoopClosureStartsOnTheConstraints) {
  const Scene scene = Load(R"(<scene>
  <body name='left' mass='1'><inertia com='0 0 -0.25' ixx='0.02' iyy='0.02' izz='0.001'/></body>
  <body name='right' mass='1'><inertia com='1 0 -0.25' ixx='0.02' iyy='0.02' izz='0.001'/></body>
  <joint name='j_left' type='revolute' parent='world' child='left' axis='0 1 0'/>
  <joint name='j_right' type='revolute' parent='world' child='right' axis='0 1 0'>
    <parent_frame xyz='1 0 0'/><child_frame xyz='1 0 0'/>
  </joint>
  <joint name='rod' type='distance' parent='left' child='right'>
    <parent_frame xyz='0 0 -0.5'/><child_frame xyz='1 0 -0.5'/>
    <param name='length' value='1'/>
  </joint>
  <state>
    <joint name='j_left' q='0.4' v='0.9'/>
    <joint name='j_right' q='0.4' v='0.9'/>
  </state>
</scene>)");
  ASSERT_EQ(scene.model.num_joints(), 3);
  const testing::ConstraintResidualsAt r = testing::ConstraintResiduals(scene.model, scene.state);
  std::printf("four-bar start: max |Φ| = %.3g, max |G ẋ| = %.3g\n", r.position, r.velocity);
  EXPECT_LT(r.position, 10 * kEpsilon);
  EXPECT_LT(r.velocity, 10 * kEpsilon);
  std::unique_ptr<Integrator> rattle = MakeIntegrator("rattle", scene.model);
  testing::ExpectConstraintsHoldEveryStep(*rattle, scene.model, scene.state, 1e-3, 100, "four-bar");
  // the loop joint has no coordinates of its own
  try {
    Load(R"(<scene>
<body name='a' mass='1'/><body name='b' mass='1'/>
<joint name='ja' type='spherical' parent='world' child='a'/>
<joint name='jb' type='spherical' parent='world' child='b'/>
<joint name='rod' type='distance' parent='a' child='b'><param name='length' value='1'/></joint>
<state><joint name='rod' q='1'/></state>
</scene>)");
    ADD_FAILURE() << "no exception";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), StartsWith("test.xml:6: joint 'rod': joint 'rod' is not a tree joint"));
  }
}

// A particle (no <inertia>) on a point spring to the world: its force is −k (L − L₀) along the
// line, exactly the element's formula; evaluated in double, to a few ε of k |L − L₀|.
TEST(Scene, PointSpringPullsWithMinusKTimesTheStretch) {
  const Scene scene = Load(R"(<scene>
  <gravity xyz='0 0 0'/>
  <body name='bob' mass='0.5' xyz='0.3 -0.4 1.2' v='0.1 0 0'/>
  <point_spring_damper name='spring' body_a='world' point_a='0 0 0' body_b='bob' point_b='0 0 0'
                       stiffness='200' rest_length='0.8' path='explicit'/>
</scene>)");
  ASSERT_EQ(scene.model.num_bodies(), 1);
  EXPECT_EQ(scene.model.body(BodyIndex(0)).inertia_G(), Mat3::Zero());  // a particle
  EXPECT_EQ(scene.state.a(BodyIndex(0)), Vec3(0.3, -0.4, 1.2));
  Eigen::VectorXd f = Eigen::VectorXd::Zero(kBodyCoords);
  CalcGeneralizedForces(scene.model, scene.state, f);
  const Vec3 p(0.3, -0.4, 1.2);
  const double L = p.norm(), k = 200.0, L0 = 0.8;
  const Vec3 expected = -k * (L - L0) * p / L;
  const Vec3 force = f.segment<3>(9);  // the entries of a, the body origin's position
  std::printf("spring: force %.17g %.17g %.17g, expected %.17g %.17g %.17g\n", force.x(), force.y(),
              force.z(), expected.x(), expected.y(), expected.z());
  EXPECT_LT((force - expected).norm(), 8 * kEpsilon * k * (L - L0));
  EXPECT_LT(f.head<9>().norm(), 8 * kEpsilon * k * (L - L0));  // no moment about the origin
}

// A joint spring-damper on a prismatic joint: the generalized force on the slider is −k (q − q₀)
// − d v; with the slider a free-standing body along x, that is the force on its origin.
TEST(Scene, JointSpringAndEffortAddUp) {
  const Scene scene = Load(R"(<scene>
  <gravity xyz='0 0 0'/>
  <body name='slider' mass='1'><inertia ixx='1' iyy='1' izz='1'/></body>
  <joint name='rail' type='prismatic' parent='world' child='slider' axis='1 0 0'/>
  <joint_spring_damper name='spring' joint='rail' stiffness='50' damping='3' rest='0.1'
                       path='explicit'/>
  <effort name='push' joint='rail' value='4'/>
  <state><joint name='rail' q='0.35' v='-0.2'/></state>
</scene>)");
  Eigen::VectorXd f = Eigen::VectorXd::Zero(kBodyCoords);
  CalcGeneralizedForces(scene.model, scene.state, f);
  const double expected = -50.0 * (0.35 - 0.1) - 3.0 * (-0.2) + 4.0;
  EXPECT_NEAR(f(9), expected, 16 * kEpsilon * 50.0);
  EXPECT_NEAR(f(10), 0.0, 16 * kEpsilon * 50.0);
}

// An effort tabulated over time: linear between samples, held outside them. At t = 0.2, between
// (0, 1) and (0.5, 3): 1 + 2 · 0.4 = 1.8, to a few ε.
TEST(Scene, TabulatedEffortInterpolatesLinearly) {
  const Scene scene = Load(R"(<scene>
  <gravity xyz='0 0 0'/>
  <body name='slider' mass='1'><inertia ixx='1' iyy='1' izz='1'/></body>
  <joint name='rail' type='prismatic' parent='world' child='slider' axis='1 0 0'/>
  <effort name='push' joint='rail'>
    <sample t='0' value='1'/>
    <sample t='0.5' value='3'/>
    <sample t='1' value='-2'/>
  </effort>
</scene>)");
  State s = scene.state;
  for (const auto& [t, expected] :
       {std::pair{-1.0, 1.0}, std::pair{0.2, 1.8}, std::pair{0.75, 0.5}, std::pair{4.0, -2.0}}) {
    s.t = t;
    Eigen::VectorXd f = Eigen::VectorXd::Zero(kBodyCoords);
    CalcGeneralizedForces(scene.model, s, f);
    EXPECT_NEAR(f(9), expected, 4 * kEpsilon * 3.0) << "t = " << t;
  }
  ExpectError(R"(<scene>
<body name='b' mass='1'/>
<joint name='j' type='prismatic' parent='world' child='b'/>
<effort name='e' joint='j'><sample t='1' value='0'/>
<sample t='0.5' value='1'/></effort>
</scene>)",
              "test.xml:5: <sample>: attribute 't' = 0.5: sample times must increase");
}

TEST(Scene, FreeBodyStartsAtItsPoseAndVelocity) {
  const Scene scene = Load(R"(<scene>
  <body name='b' mass='1' xyz='1 2 3' rpy='0.1 0.2 0.3' omega='0 0 2' v='0 1 0'>
    <inertia ixx='1' iyy='2' izz='2.5'/>
  </body>
</scene>)");
  EXPECT_LT((scene.state.R(BodyIndex(0)) - RotationFromRpy(Vec3(0.1, 0.2, 0.3))).norm(),
            4 * kEpsilon);
  EXPECT_EQ(scene.state.a(BodyIndex(0)), Vec3(1, 2, 3));
  EXPECT_LT((scene.state.AngularVelocityWorld(BodyIndex(0)) - Vec3(0, 0, 2)).norm(), 8 * kEpsilon);
  EXPECT_EQ(scene.state.Xdot(BodyIndex(0)).col(3), Vec3(0, 1, 0));
}

TEST(Scene, IncludesAreRelativeToTheSceneFile) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "orthodyn_scene_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "scene.not_xml";
  // relative to the scene file's directory, not to the working directory
  const std::filesystem::path urdf =
      std::filesystem::relative(testing::kRobots / "double_pendulum.urdf", dir);
  ASSERT_TRUE(urdf.is_relative());
  std::ofstream(file) << "<scene>\n<include urdf='" + urdf.string() + "'/>\n</scene>";
  JointRegistry registry = JointRegistry::WithBuiltins();
  const Scene scene = LoadSceneFile(file, registry);
  EXPECT_EQ(scene.source, file.string());
  EXPECT_GT(scene.model.num_bodies(), 0);
  EXPECT_TRUE(IsSceneFile(file));
  EXPECT_FALSE(IsSceneFile(testing::kRobots / "double_pendulum.urdf"));
  EXPECT_FALSE(IsSceneFile(dir / "missing.xml"));
}

// ---- errors: each names the file, the line and the element

void ExpectError(const std::string& xml, const std::string& start, const std::string& part) {
  try {
    Load(xml);
    ADD_FAILURE() << "no exception for\n" << xml;
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), StartsWith(start));
    EXPECT_THAT(e.what(), HasSubstr(part));
  }
}

const char* const kBody = "<body name='b' mass='1'/>\n";

TEST(SceneErrors, UnknownElementAndAttribute) {
  ExpectError("<scene>\n<bogus/>\n</scene>", "test.xml:2: <bogus>: unknown element in <scene>");
  ExpectError("<scene>\n<body name='b' mass='1'>\n<mass value='1'/>\n</body>\n</scene>",
              "test.xml:3: <mass>: unknown element in <body> (allowed: 'inertia')");
  ExpectError("<scene>\n<body name='b' mass='1' color='red'/>\n</scene>",
              "test.xml:2: body 'b': unknown attribute 'color'");
  ExpectError(
      "<scene>\n<body name='b' mass='1'>\n<inertia ixx='1' iyy='1' izz='1' mass='2'/>"
      "\n</body></scene>",
      "test.xml:3: <inertia>: unknown attribute 'mass'");
  ExpectError("<robot name='r'/>", "test.xml:1: robot 'r': the root element must be <scene>");
  ExpectError("<scene>\n<body name='b' mass='1'>\n</scene>",
              "test.xml:2: malformed XML: XML_ERROR_MISMATCHED_ELEMENT");
}

TEST(SceneErrors, MissingOrBadNumbers) {
  ExpectError("<scene>\n<body name='b'/>\n</scene>",
              "test.xml:2: body 'b': missing required attribute 'mass'");
  ExpectError("<scene>\n<body name='b' mass='heavy'/>\n</scene>",
              "test.xml:2: body 'b': attribute 'mass' = 'heavy': 'heavy' is not a finite number");
  ExpectError("<scene>\n<body name='b' mass='nan'/>\n</scene>",
              "test.xml:2: body 'b': attribute 'mass' = 'nan'");
  ExpectError("<scene>\n<body name='b' mass='1' xyz='1 2'/>\n</scene>",
              "test.xml:2: body 'b': attribute 'xyz' = '1 2': expected 3 numbers, got 2");
  ExpectError(std::string("<scene>\n") + kBody + "<gravity xyz='0 0 inf'/>\n</scene>",
              "test.xml:3: <gravity>: attribute 'xyz'");
}

TEST(SceneErrors, NonPhysicalBodies) {
  ExpectError("<scene>\n<body name='b' mass='-1'/>\n</scene>",
              "test.xml:2: body 'b': mass -1 is not positive");
  ExpectError(
      "<scene>\n<body name='b' mass='1'>\n<inertia ixx='1' iyy='1' izz='3'/>\n</body>"
      "</scene>",
      "test.xml:3: <inertia>: inertia of body 'b' is not physical", "triangle inequality");
  ExpectError(
      "<scene>\n<body name='b' mass='1'>\n<inertia ixx='1' iyy='1' izz='-1'/>\n</body>"
      "</scene>",
      "test.xml:3: <inertia>: inertia of body 'b' is not physical", "negative");
}

TEST(SceneErrors, UnknownNamesAndTypes) {
  const std::string head = std::string("<scene>\n") + kBody;
  ExpectError(head + "<joint name='j' type='revolute' parent='world' child='nobody'/>\n</scene>",
              "test.xml:3: joint 'j': attribute 'child': unknown body or link 'nobody'");
  ExpectError(head + "<joint name='j' type='hinge' parent='world' child='b'/>\n</scene>",
              "test.xml:3: joint 'j': unknown joint type 'hinge'", "revolute");
  ExpectError(head + "<effort name='e' joint='nothing' value='1'/>\n</scene>",
              "test.xml:3: effort 'e': attribute 'joint': unknown joint 'nothing'");
  ExpectError(head + "<state>\n<body name='ghost' xyz='0 0 1'/>\n</state>\n</scene>",
              "test.xml:4: body 'ghost': unknown body 'ghost'");
  ExpectError(head + "<output bodies='b ghost'/>\n</scene>",
              "test.xml:3: <output>: attribute 'bodies': unknown body 'ghost'");
  ExpectError(head + "<integrator name='euler'/>\n</scene>",
              "test.xml:3: integrator 'euler': unknown integrator 'euler'", "rattle");
  ExpectError(head +
                  "<joint name='j' type='revolute' parent='world' child='b'/>\n<state>"
                  "<joint name='j' q='1 2'/></state>\n</scene>",
              "test.xml:4: joint 'j': attribute 'q': expected 1 number");
}

TEST(SceneErrors, DuplicateNames) {
  const std::string head = std::string("<scene>\n") + kBody;
  ExpectError(head + kBody + "</scene>", "test.xml:3: body 'b': duplicate name");
  ExpectError(head +
                  "<joint name='j' type='revolute' parent='world' child='b'/>\n"
                  "<joint name='j' type='revolute' parent='world' child='b'/>\n</scene>",
              "test.xml:4: joint 'j': duplicate name");
  ExpectError(head +
                  "<joint name='j' type='revolute' parent='world' child='b'/>\n"
                  "<effort name='e' joint='j' value='1'/>\n"
                  "<effort name='e' joint='j' value='2'/>\n</scene>",
              "test.xml:5: effort 'e': duplicate name");
  ExpectError(head + "<duration value='1'/>\n<duration value='2'/>\n</scene>",
              "test.xml:4: <duration>: <duration> appears twice (first at test.xml:3)");
}

TEST(SceneErrors, PlacedBodyGivenAPose) {
  ExpectError(
      "<scene>\n<body name='b' mass='1' xyz='0 0 1'/>\n"
      "<joint name='j' type='revolute' parent='world' child='b'/>\n</scene>",
      "test.xml:2: body 'b': body 'b' is placed by its tree joint 'j'");
}

TEST(SceneErrors, IncludesAndPluginsThatFail) {
  ExpectError("<scene>\n<include urdf='/nonexistent/robot.urdf'/>\n</scene>",
              "test.xml:2: <include>: /nonexistent/robot.urdf: cannot be read: no such file");
  const std::filesystem::path bad =
      std::filesystem::path(::testing::TempDir()) / "orthodyn_scene_test_bad.urdf";
  std::ofstream(bad) << "<robot name='r'>\n<link name='a'>\n<inertial><mass value='-1'/>"
                        "<inertia ixx='1' iyy='1' izz='1' ixy='0' ixz='0' iyz='0'/></inertial>"
                        "</link>\n</robot>";
  ExpectError("<scene>\n\n<include urdf='" + bad.string() + "'/>\n</scene>",
              "test.xml:3: <include>: " + bad.string() + ":2: link 'a'");
  ExpectError("<scene>\n<plugin library='/nonexistent/libplugin.so'/>\n</scene>",
              "test.xml:2: <plugin>: ", "/nonexistent/libplugin.so");
  ExpectError("<scene>\n<include urdf='x.urdf' pose='1 2 3'/>\n</scene>",
              "test.xml:2: <include>: unknown attribute 'pose'");
}

TEST(SceneErrors, ReadingAMissingFile) {
  JointRegistry registry = JointRegistry::WithBuiltins();
  try {
    LoadSceneFile("/nonexistent/scene.xml", registry);
    ADD_FAILURE() << "no exception";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), StartsWith("/nonexistent/scene.xml: cannot be read: no such file"));
  }
}

}  // namespace
}  // namespace orthodyn
