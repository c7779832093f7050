// The URDF loader (io/include/orthodyn/io/urdf_loader.h): the error contract, fixed-joint merging,
// massless links, options, and the acceptance check on the shared robots — v̇ of the KKT path
// against an independent joint-space reference built from urdfdom's own data structures, with
// fixed joints as welds of un-merged links (so the merging is checked, not assumed).

#include "orthodyn/io/urdf_loader.h"

#include <console_bridge/console.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/shared_robots.h"
#include "io/urdf_reference.h"
#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/state.h"
#include "orthodyn/io/urdf_coordinates.h"
#include "orthodyn/io/urdf_error.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/joint_inputs.h"
#include "orthodyn/solvers/workspace.h"

namespace orthodyn {
namespace {

using ::testing::AllOf;
using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using ::testing::ThrowsMessage;

using testing::kRobots;
using testing::ReadText;
using testing::RobotFiles;
const Vec3 kGravity(0.0, 0.0, -9.81);

const JointRegistry& Registry() { return testing::BuiltinRegistry(); }

UrdfModel Load(const std::string& xml, const UrdfOptions& options = {}) {
  return LoadUrdfString(xml, Registry(), options, "test.urdf");
}

std::string Robot(const std::string& body) { return "<robot name='r'>" + body + "</robot>"; }

std::string Inertial(double mass, double ixx = 0.01, double iyy = 0.01, double izz = 0.01,
                     const std::string& origin = "") {
  return "<inertial>" + origin + "<mass value='" + std::to_string(mass) + "'/><inertia ixx='" +
         std::to_string(ixx) + "' iyy='" + std::to_string(iyy) + "' izz='" + std::to_string(izz) +
         "' ixy='0' ixz='0' iyz='0'/></inertial>";
}

std::string Link(const std::string& name, const std::string& inside = "") {
  return "<link name='" + name + "'>" + inside + "</link>";
}

std::string JointXml(const std::string& name, const std::string& type, const std::string& parent,
                     const std::string& child, const std::string& inside = "") {
  return "<joint name='" + name + "' type='" + type + "'><parent link='" + parent +
         "'/><child link='" + child + "'/>" + inside + "</joint>";
}

// A valid two-link robot with one hinge, to break in one place per test.
std::string Hinge(const std::string& joint_inside = "", const std::string& link_inside = "") {
  return Robot(Link("base") + JointXml("j", "continuous", "base", "arm", joint_inside) +
               Link("arm", link_inside.empty() ? Inertial(1.0) : link_inside));
}

// ------------------------------------------------------------------------------------------------
// the error contract: UrdfError naming the file and the element

TEST(UrdfLoaderErrors, MissingFile) {
  EXPECT_THAT([] { LoadUrdfFile("/nonexistent/dir/robot.urdf", Registry()); },
              ThrowsMessage<UrdfError>(
                  AllOf(HasSubstr("/nonexistent/dir/robot.urdf"), HasSubstr("cannot be read"))));
}

TEST(UrdfLoaderErrors, MalformedXml) {
  EXPECT_THAT(
      [] { Load("<robot name='r'>\n  <link name='a'>\n</robot>"); },
      ThrowsMessage<UrdfError>(AllOf(HasSubstr("test.urdf:3:"), HasSubstr("malformed XML"))));
}

TEST(UrdfLoaderErrors, UnknownJointType) {
  const std::string xml =
      Robot(Link("a") + Link("b", Inertial(1)) + JointXml("g1", "gear", "a", "b"));
  EXPECT_THAT([&] { Load(xml); },
              ThrowsMessage<UrdfError>(AllOf(HasSubstr("test.urdf:1: joint 'g1': urdfdom:"),
                                             HasSubstr("no known type [gear]"))));
}

TEST(UrdfLoaderErrors, NegativeMass) {
  EXPECT_THAT([] { Load(Hinge("", Inertial(-2.0))); },
              ThrowsMessage<UrdfError>(AllOf(HasSubstr("test.urdf:1: link 'arm':"),
                                             HasSubstr("mass must be positive, got -2"))));
}

TEST(UrdfLoaderErrors, NonPhysicalInertia) {
  // a negative principal moment: the Body validation's message, prefixed with file and link
  EXPECT_THAT([] { Load(Hinge("", Inertial(1.0, 0.1, -0.2, 0.1))); },
              ThrowsMessage<UrdfError>(AllOf(HasSubstr("test.urdf:1: link 'arm':"),
                                             HasSubstr("negative principal moment"))));
}

TEST(UrdfLoaderErrors, UnreadableInertiaIsNotSilentlyMassless) {
  // urdfdom logs the bad number and returns a model in which the link has mass 0
  const std::string inertial =
      "<inertial><mass value='1'/><inertia ixx='nan' iyy='1' izz='1' ixy='0' ixz='0' "
      "iyz='0'/></inertial>";
  EXPECT_THAT([&] { Load(Hinge("", inertial)); },
              ThrowsMessage<UrdfError>(AllOf(HasSubstr("test.urdf:1: link 'arm': urdfdom:"),
                                             HasSubstr("ixx is not a valid double"))));
}

TEST(UrdfLoaderErrors, JointCycle) {
  const std::string xml =
      Robot(Link("a") + Link("b", Inertial(1)) + Link("c", Inertial(1)) +
            JointXml("j1", "continuous", "a", "b") + JointXml("j2", "continuous", "b", "c") +
            JointXml("j3", "continuous", "c", "b"));
  EXPECT_THAT([&] { Load(xml); }, ThrowsMessage<UrdfError>(AllOf(
                                      HasSubstr("test.urdf:1: joint '"), HasSubstr("form a cycle"),
                                      HasSubstr("'j2'"), HasSubstr("'j3'"))));
  // the same loop, detached from the root
  const std::string detached =
      Robot(Link("a", Inertial(1)) + Link("b", Inertial(1)) + Link("c", Inertial(1)) +
            JointXml("j2", "fixed", "b", "c") + JointXml("j3", "fixed", "c", "b"));
  EXPECT_THAT([&] { Load(detached); },
              ThrowsMessage<UrdfError>(
                  AllOf(HasSubstr("test.urdf:1: joint '"), HasSubstr("form a cycle (links"))));
}

// A joint from a link to itself, next to other errors urdfdom reports first (a second root, an
// unreadable mass): the cycle is refused before urdfdom builds a tree it would leak (found by the
// fuzzer under LeakSanitizer).
TEST(UrdfLoaderErrors, SelfLoopIsRefusedBeforeUrdfdomParses) {
  const std::string two_roots =
      Robot(Link("a") + Link("b") + Link("c") + JointXml("j", "fixed", "b", "b"));
  EXPECT_THAT([&] { Load(two_roots); },
              ThrowsMessage<UrdfError>(AllOf(HasSubstr("test.urdf:1: joint 'j'"),
                                             HasSubstr("form a cycle (links b -> b)"))));
}

TEST(UrdfLoaderErrors, TwoParentsWithoutCycle) {
  const std::string xml =
      Robot(Link("a") + Link("b", Inertial(1)) + Link("c", Inertial(1)) + Link("d", Inertial(1)) +
            JointXml("j1", "fixed", "a", "b") + JointXml("j2", "fixed", "a", "c") +
            JointXml("j3", "fixed", "b", "d") + JointXml("j4", "fixed", "c", "d"));
  EXPECT_THAT([&] { Load(xml); },
              ThrowsMessage<UrdfError>(
                  AllOf(HasSubstr("test.urdf:1: link 'd':"), HasSubstr("child of two joints"))));
}

TEST(UrdfLoaderErrors, TwoRoots) {
  EXPECT_THAT([] { Load(Robot(Link("a", Inertial(1)) + Link("b", Inertial(1)))); },
              ThrowsMessage<UrdfError>(AllOf(HasSubstr("test.urdf:1: link 'a': urdfdom:"),
                                             HasSubstr("Two root links found: [a] and [b]"))));
}

TEST(UrdfLoaderErrors, MimicNamingAnUnknownJoint) {
  const std::string xml =
      Robot(Link("a") + Link("b", Inertial(1)) + Link("c", Inertial(1)) +
            JointXml("j1", "continuous", "a", "b") +
            JointXml("j2", "continuous", "a", "c", "<mimic joint='elbwo' multiplier='2'/>"));
  EXPECT_THAT([&] { Load(xml); },
              ThrowsMessage<UrdfError>(AllOf(HasSubstr("test.urdf:1: joint 'j2':"),
                                             HasSubstr("unknown joint 'elbwo'"))));
}

TEST(UrdfLoaderErrors, MimicCycle) {
  const std::string xml = Robot(Link("a") + Link("b", Inertial(1)) + Link("c", Inertial(1)) +
                                JointXml("j1", "continuous", "a", "b", "<mimic joint='j2'/>") +
                                JointXml("j2", "continuous", "a", "c", "<mimic joint='j1'/>"));
  EXPECT_THAT([&] { Load(xml); },
              ThrowsMessage<UrdfError>(
                  AllOf(HasSubstr("test.urdf:1: joint 'j1':"), HasSubstr("form a cycle"))));
}

TEST(UrdfLoaderErrors, NanInAnOrigin) {
  EXPECT_THAT([] { Load(Hinge("<origin xyz='0 nan 0' rpy='0 0 0'/>")); },
              ThrowsMessage<UrdfError>(
                  AllOf(HasSubstr("test.urdf:1: joint 'j': urdfdom:"), HasSubstr("[nan]"))));
  EXPECT_THAT([] { Load(Hinge("<origin xyz='0 0 0' rpy='inf 0 0'/>")); },
              ThrowsMessage<UrdfError>(HasSubstr("test.urdf:1: joint 'j': urdfdom:")));
  EXPECT_THAT(
      [] {
        Load(Hinge("",
                   "<inertial><origin xyz='nan 0 0'/><mass value='1'/><inertia "
                   "ixx='1' iyy='1' izz='1' ixy='0' ixz='0' iyz='0'/></inertial>"));
      },
      ThrowsMessage<UrdfError>(HasSubstr("test.urdf:1: link 'arm': urdfdom:")));
}

TEST(UrdfLoaderErrors, ZeroAxis) {
  EXPECT_THAT([] { Load(Hinge("<axis xyz='0 0 0'/>")); },
              ThrowsMessage<UrdfError>(
                  AllOf(HasSubstr("test.urdf:1: joint 'j':"), HasSubstr("<axis> is zero"))));
}

TEST(UrdfLoaderErrors, NegativeDamping) {
  EXPECT_THAT(
      [] { Load(Hinge("<dynamics damping='-1'/>")); },
      ThrowsMessage<UrdfError>(AllOf(HasSubstr("test.urdf:1: joint 'j':"), HasSubstr("damping"))));
}

TEST(UrdfLoaderErrors, RevoluteWithoutLimits) {
  const std::string xml =
      Robot(Link("a") + Link("b", Inertial(1)) + JointXml("j2", "revolute", "a", "b"));
  EXPECT_THAT([&] { Load(xml); },
              ThrowsMessage<UrdfError>(
                  HasSubstr("test.urdf:1: joint 'j2': urdfdom: Joint [j2] is of type REVOLUTE but "
                            "it does not specify limits")));
}

TEST(UrdfLoaderErrors, MasslessLinkBetweenTwoMovingJoints) {
  const std::string xml = Robot(Link("base") + Link("mid") + Link("tip", Inertial(1)) +
                                JointXml("j1", "continuous", "base", "mid") +
                                JointXml("j2", "continuous", "mid", "tip"));
  EXPECT_THAT([&] { Load(xml); },
              ThrowsMessage<UrdfError>(AllOf(HasSubstr("test.urdf:1: link 'mid':"),
                                             HasSubstr("joint 'j1' moves it"),
                                             HasSubstr("joint 'j2' below it"))));
}

TEST(UrdfLoaderErrors, NothingToSimulate) {
  EXPECT_THAT(
      [] { Load(Robot(Link("a", Inertial(1)))); },
      ThrowsMessage<UrdfError>(AllOf(HasSubstr("test.urdf: robot 'r'"), HasSubstr("no body"))));
}

TEST(UrdfLoaderErrors, UrdfErrorIsAModelError) { EXPECT_THROW(Load("<robot"), ModelError); }

// Every message that names a link or joint carries the line of its element; so do warnings and
// the joint specs' source. The file below puts each element on a known line.
TEST(UrdfLoaderErrors, MessagesCarryTheLineOfTheElement) {
  auto file = [](const std::string& joint_inside, const std::string& mass) {
    return "<robot name='r'>\n"       // 1
           "  <link name='base'/>\n"  // 2
           "  <link name='arm'>\n"    // 3
           "    <inertial><mass value='" +
           mass +
           "'/><inertia ixx='0.1' iyy='0.1' izz='0.1' ixy='0' ixz='0' iyz='0'/></inertial>\n"
           "  </link>\n"                                 // 5
           "  <joint name='elbow' type='continuous'>\n"  // 6
           "    <parent link='base'/><child link='arm'/>" +
           joint_inside +
           "\n"
           "  </joint>\n"
           "</robot>\n";
  };
  EXPECT_THAT([&] { Load(file("<axis xyz='0 0 0'/>", "1")); },
              ThrowsMessage<UrdfError>(HasSubstr("test.urdf:6: joint 'elbow': <axis> is zero")));
  EXPECT_THAT(
      [&] { Load(file("", "-1")); },
      ThrowsMessage<UrdfError>(HasSubstr("test.urdf:3: link 'arm': mass must be positive")));
  // urdfdom's own errors point at the element they name
  EXPECT_THAT([&] { Load(file("<limit effort='x'/>", "1")); },
              ThrowsMessage<UrdfError>(HasSubstr("test.urdf:6: joint 'elbow': urdfdom:")));
  const UrdfModel robot = Load(file("", "1"));
  EXPECT_EQ(robot.model.joint(robot.joints.at(0)).spec().source, "test.urdf:6");
}

// ------------------------------------------------------------------------------------------------
// inertias: what is simulated must be physical; what is only written gets a warning

// A torso on a hinge, an antenna (10 g, principal moments -3.5e-8, 3.5e-8, 9.1e-8 kg m²: not a
// physical body) fixed 0.2 m above it, and a head whose moments are round-off of zero (±2.4e-35
// from a product of inertia, which is still negative relative to itself) fixed to the torso too.
const char* kTorsoWithAntenna = R"(<robot name="antenna">
  <link name="base"/>
  <joint name="waist" type="continuous">
    <parent link="base"/><child link="torso"/><axis xyz="0 0 1"/>
  </joint>
  <link name="torso">
    <inertial><mass value="5"/>
      <inertia ixx="0.1" iyy="0.1" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="antenna_joint" type="fixed">
    <parent link="torso"/><child link="antenna"/><origin xyz="0 0 0.2"/>
  </joint>
  <link name="antenna">
    <inertial><mass value="0.01"/>
      <inertia ixx="-3.5e-8" iyy="3.5e-8" izz="9.1e-8" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="neck" type="fixed">
    <parent link="torso"/><child link="head"/>
  </joint>
  <link name="head">
    <inertial><mass value="0.5"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="2.4e-35" ixz="0" iyz="0"/></inertial>
  </link>
</robot>)";

TEST(UrdfLoaderInertia, NonPhysicalLinksFixedToAPhysicalBodyLoadWithAWarning) {
  const UrdfModel robot = Load(kTorsoWithAntenna);
  ASSERT_EQ(robot.model.num_bodies(), 1);
  EXPECT_THAT(robot.warnings,
              Contains("test.urdf:13: link 'antenna': its inertia is not physical (principal "
                       "moments -3.5e-08, 3.5e-08, 9.1e-08 kg m²: a negative principal moment); "
                       "accepted: it is merged through fixed joint 'antenna_joint' into body "
                       "'torso', whose inertia is physical and is what is simulated"));
  EXPECT_THAT(robot.warnings,
              Contains(AllOf(StartsWith("test.urdf:20: link 'head': its inertia is not physical "
                                        "(principal moments -2.4e-35, "),
                             HasSubstr("2.4e-35 kg m²: a negative principal moment"),
                             HasSubstr("merged through fixed joint 'neck' into body 'torso'"))));
  EXPECT_EQ(robot.warnings.size(), 2u) << ::testing::PrintToString(robot.warnings);
  // the simulated body, by hand: m = 5.51, c = (0, 0, 0.01·0.2/5.51); the antenna adds its own
  // moments and m d² about x and y, the head m d² with d = c_z
  const Body& torso = robot.model.body(BodyIndex(0));
  const double m = 5.51, cz = 0.002 / m;
  EXPECT_NEAR(torso.mass(), m, 1e-15 * m);
  EXPECT_NEAR(torso.com().z(), cz, 1e-15);
  const double d_antenna = 0.2 - cz,
               Ixx = 0.1 - 3.5e-8 + 5.0 * cz * cz + 0.01 * d_antenna * d_antenna + 0.5 * cz * cz;
  EXPECT_NEAR(torso.inertia_G()(0, 0), Ixx, 1e-15);
  EXPECT_NEAR(torso.inertia_G()(2, 2), 0.05 + 9.1e-8, 1e-15);
}

TEST(UrdfLoaderInertia, NonPhysicalLinkWeldedToTheWorldLoadsWithAWarning) {
  const std::string xml =
      Robot(Link("base",
                 "<inertial><mass value='1'/><inertia ixx='-1' iyy='1' izz='1' ixy='0' "
                 "ixz='0' iyz='0'/></inertial>") +
            JointXml("j", "continuous", "base", "arm") + Link("arm", Inertial(1.0)));
  const UrdfModel robot = Load(xml);
  EXPECT_THAT(robot.warnings,
              Contains(AllOf(StartsWith("test.urdf:1: link 'base': its inertia is not physical"),
                             HasSubstr("welded to the world, so its inertia is not simulated"))));
}

TEST(UrdfLoaderInertia, MergedBodyThatIsStillNonPhysicalIsRefusedNamingItsLinks) {
  // a plate whose moment -0.5 kg m² no torso of 0.1 kg m² can make up for
  const std::string xml =
      Robot(Link("base") + JointXml("j", "continuous", "base", "torso") +
            Link("torso", Inertial(1.0, 0.1, 0.1, 0.1)) +
            JointXml("plate_joint", "fixed", "torso", "plate") +
            Link("plate",
                 "<inertial><mass value='0.1'/><inertia ixx='-0.5' iyy='0.5' izz='0.5' "
                 "ixy='0' ixz='0' iyz='0'/></inertial>"));
  EXPECT_THAT([&] { Load(xml); },
              ThrowsMessage<UrdfError>(AllOf(
                  HasSubstr("test.urdf:1: link 'torso': body 'torso', merged from links 'torso', "
                            "'plate' across fixed joints, is not physical: inertia has a negative "
                            "principal moment (principal moments -0.4"))));
  // with merge_fixed = false the plate is its own body, and refused as itself
  UrdfOptions welded;
  welded.merge_fixed = false;
  EXPECT_THAT([&] { Load(xml, welded); },
              ThrowsMessage<UrdfError>(
                  HasSubstr("test.urdf:1: link 'plate': inertia has a negative principal moment")));
}

TEST(UrdfLoaderInertia, RoundOffNegativeMomentOnAMovingBodyLoads) {
  // -1e-32 next to 0.01: 1e-30 relative, far below the 16 ε round-off tolerance (body.cc)
  const UrdfModel robot =
      Load(Hinge("",
                 "<inertial><mass value='1'/><inertia ixx='-1e-32' iyy='0.01' izz='0.01' "
                 "ixy='0' ixz='0' iyz='0'/></inertial>"));
  ASSERT_EQ(robot.model.num_bodies(), 1);
  EXPECT_THAT(robot.warnings,
              Contains(HasSubstr("test.urdf:1: body 'arm': zero principal moment")));
}

TEST(UrdfLoaderInertia, NumbersTooLargeToComputeWithAreRefusedNamingTheLink) {
  // finite, but m·g is infinite; and so would be every energy
  EXPECT_THAT(
      [] {
        Load(Hinge("",
                   "<inertial><mass value='1e308'/><inertia ixx='1' iyy='1' izz='1' ixy='0' "
                   "ixz='0' iyz='0'/></inertial>"));
      },
      ThrowsMessage<UrdfError>(HasSubstr(
          "test.urdf:1: link 'arm': mass 1e+308 kg is too large to compute with (m·g = inf N")));
  EXPECT_THAT(
      [] {
        Load(Hinge("",
                   "<inertial><mass value='1'/><inertia ixx='1e300' iyy='1e300' izz='1e300' "
                   "ixy='0' ixz='0' iyz='0'/></inertial>"));
      },
      ThrowsMessage<UrdfError>(HasSubstr("test.urdf:1: link 'arm': inertia about the body origin "
                                         "is too large to compute with")));
  // also where the link would not be simulated: bad numbers are bad input
  EXPECT_THAT(
      [] {
        Load(Robot(Link("base",
                        "<inertial><mass value='1e308'/><inertia ixx='1' iyy='1' "
                        "izz='1' ixy='0' ixz='0' iyz='0'/></inertial>") +
                   JointXml("j", "continuous", "base", "arm") + Link("arm", Inertial(1.0))));
      },
      ThrowsMessage<UrdfError>(HasSubstr("test.urdf:1: link 'base': mass 1e+308 kg")));
}

// urdfdom's console output is captured, never printed, and the caller's handler comes back.
class RecordingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel, const char*, int) override {
    lines.push_back(text);
  }
  std::vector<std::string> lines;
};

TEST(UrdfLoaderConsole, NothingIsPrintedAndTheCallersHandlerIsRestored) {
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  EXPECT_THROW(Load(Robot(Link("a") + Link("b", Inertial(1)) + JointXml("g", "gear", "a", "b"))),
               UrdfError);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");

  console_bridge::OutputHandler* original = console_bridge::getOutputHandler();
  RecordingHandler mine;
  console_bridge::useOutputHandler(&mine);
  const console_bridge::LogLevel level = console_bridge::getLogLevel();
  EXPECT_THROW(Load(Robot(Link("a") + Link("b", Inertial(1)) + JointXml("g", "gear", "a", "b"))),
               UrdfError);
  EXPECT_TRUE(mine.lines.empty()) << "the loader's messages reached the caller's handler";
  EXPECT_EQ(console_bridge::getOutputHandler(), &mine);
  EXPECT_EQ(console_bridge::getLogLevel(), level);
  console_bridge::log(__FILE__, __LINE__, console_bridge::CONSOLE_BRIDGE_LOG_ERROR, "after");
  EXPECT_THAT(mine.lines, Contains("after"));
  console_bridge::useOutputHandler(original);
}

// ------------------------------------------------------------------------------------------------
// merging, frames, massless links, joint specs

Mat3 Ry(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
Mat3 Rz(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

// A hinge from a massless root, an arm with a tool fixed to it (the tool turned by 90° about y),
// and a massless tip frame on the tool.
const char* kArmWithTool = R"(
<robot name="arm_with_tool">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.5" rpy="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="2" effort="30" velocity="4"/>
    <dynamics damping="0.5" friction="0.2"/>
  </joint>
  <link name="arm">
    <inertial><origin xyz="0.1 0 0"/><mass value="2"/>
      <inertia ixx="0.01" iyy="0.02" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="arm"/><child link="tool"/>
    <origin xyz="0.4 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="tool">
    <inertial><origin xyz="0 0 0.05"/><mass value="1"/>
      <inertia ixx="0.004" iyy="0.005" izz="0.006" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="tip_frame" type="fixed">
    <parent link="tool"/><child link="tip"/><origin xyz="0 0 0.1"/>
  </joint>
  <link name="tip"/>
</robot>)";

TEST(UrdfLoaderMerging, FixedChildFoldedIntoParent) {
  const UrdfModel robot = Load(kArmWithTool);
  ASSERT_EQ(robot.model.num_bodies(), 1);
  const Body& arm = robot.model.body(BodyIndex(0));
  EXPECT_EQ(arm.name(), "arm");
  // by hand: the tool's COM (0, 0, 0.05) is at Ry(90°)(0, 0, 0.05) + (0.4, 0, 0) = (0.45, 0, 0)
  // on the arm; Ry(90°) swaps the x and z moments of diag(0.004, 0.005, 0.006).
  EXPECT_DOUBLE_EQ(arm.mass(), 3.0);
  const double cx = (2.0 * 0.1 + 1.0 * 0.45) / 3.0;
  EXPECT_LE((arm.com() - Vec3(cx, 0, 0)).norm(), 1e-15);
  const double d_arm = 0.1 - cx, d_tool = 0.45 - cx;
  const double parallel = 2.0 * d_arm * d_arm + 1.0 * d_tool * d_tool;
  const Vec3 moments(0.01 + 0.006, 0.02 + 0.005 + parallel, 0.03 + 0.004 + parallel);
  EXPECT_LE((arm.inertia_G() - Mat3(moments.asDiagonal())).norm(), 1e-15) << arm.inertia_G();

  // every link is a frame: base on the world, tool and tip on the arm
  ASSERT_EQ(robot.frames.size(), 4u);
  const UrdfFrame* base = robot.FindFrame("base");
  const UrdfFrame* tool = robot.FindFrame("tool");
  const UrdfFrame* tip = robot.FindFrame("tip");
  ASSERT_TRUE(base && tool && tip && robot.FindFrame("arm"));
  EXPECT_EQ(base->body, kWorld);
  EXPECT_EQ(tool->body, BodyIndex(0));
  EXPECT_EQ(tip->body, BodyIndex(0));
  EXPECT_LE((tool->X_BF.leftCols<3>() - Ry(M_PI / 2)).norm(), 1e-15);
  EXPECT_LE((tool->X_BF.col(3) - Vec3(0.4, 0, 0)).norm(), 1e-15);
  EXPECT_LE((tip->X_BF.col(3) - Vec3(0.5, 0, 0)).norm(), 1e-15);
  EXPECT_EQ(robot.FindFrame("arm")->X_BF, Mat34::Identity());
  EXPECT_EQ(robot.FindFrame("nope"), nullptr);

  EXPECT_THAT(robot.left_out, Contains(HasSubstr("fixed joint 'tool_mount': link 'tool' is "
                                                 "merged into body 'arm'")));
  EXPECT_THAT(robot.left_out, Contains(HasSubstr("fixed joint 'tip_frame'")));
}

TEST(UrdfLoaderMerging, JointSpecFromTheUrdfJointFrame) {
  const UrdfModel robot = Load(kArmWithTool);
  ASSERT_EQ(robot.joint_names, std::vector<std::string>{"shoulder"});
  ASSERT_EQ(robot.model.num_joints(), 1);
  const JointSpec& spec = robot.model.joint(robot.joints[0]).spec();
  EXPECT_EQ(spec.type, "revolute");
  EXPECT_EQ(spec.source, "test.urdf:4");  // the <joint name="shoulder"> line
  EXPECT_EQ(spec.bodies, (std::vector<BodyIndex>{kWorld, BodyIndex(0)}));
  EXPECT_LE((spec.X_PJ.leftCols<3>() - Rz(0.3)).norm(), 1e-15);
  EXPECT_LE((spec.X_PJ.col(3) - Vec3(0, 0, 0.5)).norm(), 1e-15);
  EXPECT_EQ(spec.X_CJ, Mat34::Identity());
  EXPECT_EQ(spec.axis, Vec3::UnitY());
  EXPECT_EQ(spec.lower, std::vector<double>{-1.0});
  EXPECT_EQ(spec.upper, std::vector<double>{2.0});
  EXPECT_EQ(spec.effort_limit, std::vector<double>{30.0});
  EXPECT_EQ(spec.velocity_limit, std::vector<double>{4.0});
  // damping → a JointSpringDamper; friction recorded, not simulated
  int dampers = 0;
  for (const auto& f : robot.model.force_elements()) {
    dampers += dynamic_cast<const JointSpringDamper*>(f.get()) != nullptr;
  }
  EXPECT_EQ(dampers, 1);
  EXPECT_EQ(robot.friction, std::vector<double>{0.2});
  EXPECT_THAT(robot.left_out,
              Contains(HasSubstr("joint 'shoulder': friction 0.2 is recorded but not simulated")));
  EXPECT_EQ(robot.model.gravity(), kGravity);
}

TEST(UrdfLoaderMerging, MergedAndWeldedGiveTheSameMotion) {
  UrdfOptions welded;
  welded.merge_fixed = false;
  const UrdfModel merged_robot = Load(kArmWithTool);
  const UrdfModel welded_robot = Load(kArmWithTool, welded);
  // the massless tip is merged into the tool even so
  ASSERT_EQ(welded_robot.model.num_bodies(), 2);
  EXPECT_EQ(welded_robot.model.joint(JointIndex(1)).spec().type, "fixed");
  EXPECT_EQ(welded_robot.model.joint(JointIndex(1)).num_rows(), 6);
  EXPECT_EQ(welded_robot.FindFrame("tip")->body, welded_robot.model.FindBody("tool"));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, u(rng));
    const Eigen::VectorXd v = Eigen::VectorXd::Constant(1, u(rng));
    const Eigen::VectorXd tau = Eigen::VectorXd::Constant(1, u(rng));
    const Eigen::VectorXd a = testing::UrdfKktAcceleration(merged_robot, q, v, tau);
    const Eigen::VectorXd b = testing::UrdfKktAcceleration(welded_robot, q, v, tau);
    EXPECT_LE(testing::RelativeError(a, b), 1e-10) << a.transpose() << " vs " << b.transpose();
  }
}

TEST(UrdfLoaderMasslessLinks, ChainEndOnAMovingJointIsLeftOut) {
  const std::string xml = Robot(Link("base") + Link("arm", Inertial(1)) + Link("camera") +
                                JointXml("j", "continuous", "base", "arm") +
                                JointXml("pan", "continuous", "arm", "camera"));
  const UrdfModel robot = Load(xml);
  EXPECT_EQ(robot.joint_names, std::vector<std::string>{"j"});
  EXPECT_EQ(robot.model.num_bodies(), 1);
  EXPECT_EQ(robot.FindFrame("camera"), nullptr);
  EXPECT_THAT(robot.left_out, Contains(AllOf(HasSubstr("joint 'pan'"), HasSubstr("'camera'"),
                                             HasSubstr("left out"))));
}

TEST(UrdfLoaderMasslessLinks, MassZeroIsMassless) {
  const std::string xml =
      Robot(Link("base") + Link("arm", Inertial(1)) + Link("marker", Inertial(0.0, 0.0, 0.0, 0.0)) +
            JointXml("j", "continuous", "base", "arm") + JointXml("m", "fixed", "arm", "marker"));
  const UrdfModel robot = Load(xml);
  EXPECT_DOUBLE_EQ(robot.model.body(BodyIndex(0)).mass(), 1.0);
  EXPECT_EQ(robot.FindFrame("marker")->body, BodyIndex(0));
}

TEST(UrdfLoaderOrder, MovableJointsInDocumentOrder) {
  // names against alphabetical order, children listed before their parents
  const std::string xml = Robot(Link("base") + JointXml("zeta", "continuous", "base", "l1") +
                                JointXml("beta", "prismatic", "l1", "l2",
                                         "<limit lower='0' upper='1' effort='1' velocity='1'/>") +
                                JointXml("fix", "fixed", "l2", "l3") +
                                JointXml("alpha", "planar", "base", "l4", "<axis xyz='0 0 1'/>") +
                                Link("l1", Inertial(1)) + Link("l2", Inertial(1)) +
                                Link("l3", Inertial(1)) + Link("l4", Inertial(1)));
  const UrdfModel robot = Load(xml);
  EXPECT_EQ(robot.joint_names, (std::vector<std::string>{"zeta", "beta", "alpha"}));
  EXPECT_EQ(robot.model.joint(robot.joints[2]).type_name(), "planar");
  const JointSpace space(robot.model);
  const UrdfJointMap map(robot, space);
  EXPECT_EQ(map.num_velocities(), 5);  // 1 + 1 + 3
  EXPECT_EQ(map.offset(2), 2);
}

TEST(UrdfLoaderFloating, FloatingJointLeavesAFreeBody) {
  const std::string xml = Robot(Link("base") + Link("ball", Inertial(1)) +
                                JointXml("free", "floating", "base", "ball"));
  const UrdfModel robot = Load(xml);
  EXPECT_EQ(robot.model.num_joints(), 0);
  EXPECT_EQ(robot.free_bodies, std::vector<BodyIndex>{BodyIndex(0)});
  EXPECT_FALSE(robot.has_joint_space());
  EXPECT_TRUE(robot.joint_names.empty());
  EXPECT_THAT(robot.left_out, Contains(HasSubstr("floating joint 'free'")));
  EXPECT_THROW(JointSpace{robot.model}, ModelError);
}

TEST(UrdfLoaderFloating, FloatingBaseMakesTheRootBodyFree) {
  const std::string xml = Robot(Link("base") + Link("torso", Inertial(5)) +
                                Link("leg", Inertial(1)) + JointXml("w", "fixed", "base", "torso") +
                                JointXml("hip", "continuous", "torso", "leg"));
  UrdfOptions floating;
  floating.floating_base = true;
  // fixed base: the root and the torso fixed to it are the world
  const UrdfModel fixed = Load(xml);
  EXPECT_EQ(fixed.model.num_bodies(), 1);
  EXPECT_EQ(fixed.FindFrame("torso")->body, kWorld);
  // floating base: the massless root merged with the torso is one free body
  const UrdfModel robot = Load(xml, floating);
  ASSERT_EQ(robot.model.num_bodies(), 2);
  EXPECT_EQ(robot.model.body(BodyIndex(0)).name(), "base");
  EXPECT_DOUBLE_EQ(robot.model.body(BodyIndex(0)).mass(), 5.0);
  EXPECT_EQ(robot.free_bodies, std::vector<BodyIndex>{BodyIndex(0)});
  EXPECT_EQ(robot.joint_names, std::vector<std::string>{"hip"});
  // a root named "world" is the world
  const std::string on_world = Robot(
      Link("world") + Link("torso", Inertial(5)) + Link("leg", Inertial(1)) +
      JointXml("w", "fixed", "world", "torso") + JointXml("hip", "continuous", "torso", "leg"));
  const UrdfModel welded = Load(on_world, floating);
  EXPECT_TRUE(welded.free_bodies.empty());
  EXPECT_THAT(welded.left_out, Contains(HasSubstr("named 'world'")));
}

TEST(UrdfLoaderBuilder, AddsToAnExistingBuilder) {
  ModelBuilder builder;
  const BodyIndex extra = builder.AddBody(Body("extra", 1.0, Vec3::Zero(), Mat3::Identity()));
  const UrdfInfo info = AddUrdfString(kArmWithTool, Registry(), {}, "arm.urdf", &builder);
  ASSERT_EQ(info.joints.size(), 1u);
  EXPECT_EQ(info.FindFrame("tool")->body, BodyIndex(extra.value() + 1));
  EXPECT_EQ(info.robot_name, "arm_with_tool");
  // the same robot again clashes by name
  EXPECT_THAT([&] { AddUrdfString(kArmWithTool, Registry(), {}, "arm.urdf", &builder); },
              ThrowsMessage<UrdfError>(
                  AllOf(HasSubstr("arm.urdf:10: link 'arm':"), HasSubstr("exists already"))));
  const Model model = std::move(builder).Build();
  EXPECT_EQ(model.num_bodies(), 2);
  EXPECT_EQ(model.gravity(), Vec3::Zero());  // AddUrdf* leave gravity alone
}

// ------------------------------------------------------------------------------------------------
// the acceptance check on the shared robots

TEST(UrdfRobots, KktAccelerationsMatchTheJointSpaceReference) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const std::vector<std::filesystem::path> files = RobotFiles();
  ASSERT_FALSE(files.empty()) << "no .urdf in " << kRobots;
  for (const auto& path : files) {
    SCOPED_TRACE(path.filename().string());
    const UrdfModel robot = LoadUrdfFile(path, Registry());
    const testing::ReferenceComparison c = testing::CompareWithUrdfReference(
        robot, ReadText(path), kGravity, /*trials=*/20, /*seed=*/2024, /*tolerance=*/1e-8);
    EXPECT_EQ(static_cast<int>(robot.mimics.size()), c.mimics);
    std::cout << "  " << path.filename().string() << ": " << c.num_bodies << " bodies from "
              << c.num_links << " links, " << c.dof << " DoF"
              << (c.mimics > 0 ? " + " + std::to_string(c.mimics) + " mimic (coupled)" : "")
              << "; over 20 states: largest relative error of v-dot " << c.worst_vdot
              << ", largest link-frame error " << c.worst_frame << "\n";
  }
}

// merge_fixed = false keeps the links with mass as welded bodies; the motion is the same.
TEST(UrdfRobots, MergedAndWeldedAgree) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  UrdfOptions welded;
  welded.merge_fixed = false;
  for (const char* name : {"ur5_robot.urdf", "kinova.urdf", "panda.urdf"}) {
    SCOPED_TRACE(name);
    const UrdfModel a = LoadUrdfFile(kRobots / name, Registry());
    const UrdfModel b = LoadUrdfFile(kRobots / name, Registry(), welded);
    // ur5's fixed links are on the world or massless: nothing to weld there
    EXPECT_GE(b.model.num_bodies(), a.model.num_bodies());
    std::cout << "  " << name << ": " << a.model.num_bodies() << " bodies merged, "
              << b.model.num_bodies() << " with merge_fixed = false\n";
    EXPECT_EQ(a.joint_names, b.joint_names);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const int n = static_cast<int>(a.joint_names.size());
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::VectorXd q(n), v(n), tau(n);
      for (int k = 0; k < n; ++k) {
        q(k) = 0.02 * u(rng) + 0.02;  // the panda's fingers stay inside [0, 0.04]
        v(k) = u(rng);
        tau(k) = u(rng);
      }
      EXPECT_LE(testing::RelativeError(testing::UrdfKktAcceleration(b, q, v, tau),
                                       testing::UrdfKktAcceleration(a, q, v, tau)),
                1e-9);
    }
  }
}

// Floating base: no JointSpace (the base has no tree joint), so every body is placed from the
// reference's forward kinematics, efforts enter through each joint's velocity map (f += Vᵀτ), and
// v̇ is read back per joint (V ẍ + V̇ ẋ) and, for the base, from its ẍ:
// ω̇ = vee(Rᵀ R̈) (body axes), ν̇ = d/dt (Rᵀ ȧ) = Ṙᵀ ȧ + Rᵀ ä, the reference's free-joint velocities.
TEST(UrdfRobots, FloatingBaseMatchesTheReference) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  UrdfOptions floating;
  floating.floating_base = true;
  for (const char* name : {"solo12.urdf", "anymal.urdf", "simple_humanoid.urdf"}) {
    SCOPED_TRACE(name);
    const std::string xml = ReadText(kRobots / name);
    const UrdfModel robot = LoadUrdfFile(kRobots / name, Registry(), floating);
    const Model& model = robot.model;
    ASSERT_EQ(robot.free_bodies.size(), 1u);
    const BodyIndex base = robot.free_bodies[0];
    const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
    const testing::UrdfReference ref = testing::BuildUrdfReference(*urdf, /*floating_base=*/true);
    const testing::ReferenceTree tree(ref.joints, ref.bodies, kGravity);
    ASSERT_EQ(model.body(base).name(), ref.links[0]);
    std::map<std::string, int> ref_body;
    for (size_t i = 0; i < ref.links.size(); ++i) ref_body[ref.links[i]] = static_cast<int>(i);
    const int nw = static_cast<int>(robot.joint_names.size());
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double worst = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q = Eigen::VectorXd::Zero(tree.nq()), v = Eigen::VectorXd::Zero(tree.nv());
      Eigen::VectorXd tau_full = Eigen::VectorXd::Zero(tree.nv());
      for (int i = 0; i < 6; ++i) {
        q(i) = (i < 3 ? 0.5 : 1.5) * u(rng);  // |φ| < π
        v(i) = 2.0 * u(rng);
      }
      Eigen::VectorXd tau(nw);
      for (int k = 0; k < nw; ++k) {
        const int r = ref.joint_of.at(robot.joint_names[static_cast<size_t>(k)]);
        q(tree.position_offset(r)) = M_PI * u(rng);
        v(tree.velocity_offset(r)) = 2.0 * u(rng);
        tau(k) = 5.0 * u(rng);
        tau_full(tree.velocity_offset(r)) = tau(k);
      }
      const Eigen::VectorXd expected = tree.Acceleration(q, v, tau_full);

      State s(model);
      for (int b = 0; b < model.num_bodies(); ++b) {
        const int r = ref_body.at(model.body(BodyIndex(b)).name());
        Mat3 R;
        Vec3 a, omega, adot;
        tree.BodyPose(q, r, &R, &a);
        tree.BodyVelocity(q, v, r, &omega, &adot);
        s.SetBody(BodyIndex(b), R, a, omega, adot, VelocityFrame::kWorldAxes);
      }
      CheckState(model, s);
      JointInputs inputs(model);
      inputs.Bind(s.x, &s.xdot, 0.0);
      auto scatter = [&](const Joint& joint, const Eigen::MatrixXd& block, Eigen::VectorXd* all,
                         bool gather, Eigen::VectorXd* local) {
        for (int k = 0; k < joint.num_bodies(); ++k) {
          const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
          if (b == kWorld) continue;
          if (gather) {
            local->segment<kBodyCoords>(kBodyCoords * k) =
                all->segment<kBodyCoords>(kBodyCoords * b.value());
          } else {
            all->segment<kBodyCoords>(kBodyCoords * b.value()) +=
                block.middleCols<kBodyCoords>(kBodyCoords * k).transpose() * (*local);
          }
        }
      };
      Eigen::VectorXd f = Eigen::VectorXd::Zero(model.num_coordinates());
      for (int k = 0; k < nw; ++k) {
        const Joint& joint = model.joint(robot.joints[static_cast<size_t>(k)]);
        Eigen::MatrixXd V(1, kBodyCoords * joint.num_bodies());
        joint.CalcVelocityMap(inputs.input(robot.joints[static_cast<size_t>(k)].value()), V);
        Eigen::VectorXd t = Eigen::VectorXd::Constant(1, tau(k));
        scatter(joint, V, &f, false, &t);
      }
      Workspace ws(model);
      CalcForwardDynamics(model, s, &ws, &f);
      Eigen::VectorXd got = Eigen::VectorXd::Zero(tree.nv());
      const Mat3 R = s.R(base), Rdot = s.Xdot(base).leftCols<3>();
      const Eigen::Map<const Mat34> Xddot(ws.xddot.data() + kBodyCoords * base.value());
      const Mat3 RtRddot = R.transpose() * Xddot.leftCols<3>();
      got.segment<3>(0) = 0.5 * Vec3(RtRddot(2, 1) - RtRddot(1, 2), RtRddot(0, 2) - RtRddot(2, 0),
                                     RtRddot(1, 0) - RtRddot(0, 1));
      got.segment<3>(3) = Rdot.transpose() * s.Xdot(base).col(3) + R.transpose() * Xddot.col(3);
      for (int k = 0; k < nw; ++k) {
        const JointIndex j = robot.joints[static_cast<size_t>(k)];
        const Joint& joint = model.joint(j);
        Eigen::MatrixXd V(1, kBodyCoords * joint.num_bodies());
        Eigen::VectorXd bias(1), local = Eigen::VectorXd::Zero(kBodyCoords * joint.num_bodies());
        joint.CalcVelocityMap(inputs.input(j.value()), V);
        joint.CalcVelocityMapBias(inputs.input(j.value()), bias);
        Eigen::VectorXd xddot = ws.xddot;
        scatter(joint, V, &xddot, true, &local);
        got(tree.velocity_offset(ref.joint_of.at(robot.joint_names[static_cast<size_t>(k)]))) =
            (V * local)(0) + bias(0);
      }
      const double err = testing::RelativeError(got, expected);
      worst = std::max(worst, err);
      EXPECT_LE(err, 1e-8) << "trial " << trial << "\n got  " << got.transpose() << "\n want "
                           << expected.transpose();
    }
    std::cout << "  " << name << " (floating base): " << model.num_bodies() << " bodies, 6 + " << nw
              << " DoF; over 20 states: largest relative error of v-dot " << worst << "\n";
  }
}

TEST(UrdfRobots, WhatIsReported) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const UrdfModel ur5 = LoadUrdfFile(kRobots / "ur5_robot.urdf", Registry());
  EXPECT_EQ(ur5.joint_names.size(), 6u);
  EXPECT_EQ(ur5.robot_name, "ur5");
  EXPECT_EQ(ur5.source, (kRobots / "ur5_robot.urdf").string());
  EXPECT_THAT(ur5.left_out, Contains(HasSubstr("fixed joint 'world_joint'")));
  EXPECT_THAT(ur5.left_out, Contains(HasSubstr("fixed joint 'ee_fixed_joint'")));
  const UrdfModel panda = LoadUrdfFile(kRobots / "panda.urdf", Registry());
  ASSERT_EQ(panda.mimics.size(), 1u);
  EXPECT_EQ(panda.mimics[0].follower, "panda_finger_joint2");
  EXPECT_EQ(panda.mimics[0].leader, "panda_finger_joint1");
  EXPECT_EQ(panda.mimics[0].multiplier, 1.0);
  EXPECT_EQ(panda.model.joint(panda.mimics[0].coupling).type_name(), "coupling");
  EXPECT_EQ(panda.joint_names.size(), 8u);  // 7 arm joints + the leading finger
  for (const char* legged : {"solo12.urdf", "anymal.urdf"}) {
    UrdfOptions floating;
    floating.floating_base = true;
    const UrdfModel robot = LoadUrdfFile(kRobots / legged, Registry(), floating);
    EXPECT_EQ(robot.free_bodies.size(), 1u) << legged;
    EXPECT_EQ(robot.joint_names.size(), 12u) << legged;
  }
}

}  // namespace
}  // namespace orthodyn
