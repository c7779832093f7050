// `orthodyn info` (io/cli/command_info.h) on the shared robots.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "run_cli.h"

namespace orthodyn::cli::testing {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(CliInfo, Ur5MergedFixedJointsAndSixDegreesOfFreedom) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const std::string file = (kRobots / "ur5_robot.urdf").string();
  const Result r = RunCli({"info", file});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, StartsWith("robot: ur5 (" + file + ")\n"));
  EXPECT_THAT(r.out, HasSubstr("\ndegrees of freedom: 6\n"));
  EXPECT_THAT(r.out, HasSubstr("\nbodies: 6 "));
  // every fixed joint of the file, merged into a body or into the world
  for (const char* joint : {"world_joint", "base_link-base_fixed_joint", "ee_fixed_joint",
                            "wrist_3_link-tool0_fixed_joint"}) {
    EXPECT_THAT(r.out, HasSubstr(std::string("fixed joint '") + joint + "'")) << joint;
  }
  EXPECT_THAT(r.out, HasSubstr("wrist_3_link: 0.1879 kg (merged links: ee_link, tool0)"));
  EXPECT_THAT(r.out, HasSubstr("shoulder_pan_joint: revolute, position [-6.28319, 6.28319] rad"));
  EXPECT_THAT(r.out, HasSubstr("total mass (moving): "));
  EXPECT_THAT(r.out, HasSubstr("welded to the world: base_link, base, world"));
  EXPECT_THAT(r.out, AllOf(HasSubstr("joint limits and efforts are recorded, not enforced"),
                           HasSubstr("joint friction is recorded, not simulated")));
}

TEST(CliInfo, PandaMimicCoupling) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const Result r = RunCli({"info", (kRobots / "panda.urdf").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("mimic couplings: 1\n  panda_finger_joint2 = 1·panda_finger_joint1 "
                               "+ 0\n"));
  EXPECT_THAT(r.out, HasSubstr("(mimic follower of panda_finger_joint1)"));
  EXPECT_THAT(r.out, HasSubstr("\ndegrees of freedom: 8\n"));
}

TEST(CliInfo, FloatingBase) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const Result r = RunCli({"info", (kRobots / "solo12.urdf").string(), "--floating-base"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("degrees of freedom: 18 (12 of joints + 6 of free bodies)"));
  EXPECT_THAT(r.out, HasSubstr("base: floating"));
  EXPECT_THAT(r.out, HasSubstr("base_link: 1.16115 kg (free body: 6 degrees of freedom)"));
}

TEST(CliInfo, WarningsFrictionAndDamping) {
  // needs no shared robot: a hinge whose inertia violates the triangle inequality
  const Result r = RunCli({"info", (kData / "triangle_warning.urdf").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("warnings: 1\n"));
  EXPECT_THAT(r.out, HasSubstr("triangle inequality"));
  EXPECT_THAT(r.out, HasSubstr("friction 0.2 (recorded, not simulated)"));
  EXPECT_THAT(r.out, HasSubstr("damped (simulated)"));
  EXPECT_THAT(r.out, HasSubstr("j: continuous"));
  EXPECT_THAT(r.out, HasSubstr("total mass (moving): 1 kg"));
}

TEST(CliInfo, WarnsAboutANonPhysicalLinkFixedToAPhysicalBody) {
  // an antenna whose own inertia is not physical, merged into the torso it is fixed to
  const std::string file = (kData / "nonphysical_fixed_link.urdf").string();
  const Result r = RunCli({"info", file});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out,
              HasSubstr("warnings: 1\n  " + file +
                        ":6: link 'antenna': its inertia is not physical (principal moments "
                        "-3.5e-08, 3.5e-08, 9.1e-08 kg m²: a negative principal moment); "
                        "accepted: it is merged through fixed joint 'antenna_joint' into "
                        "body 'torso', whose inertia is physical and is what is simulated\n"));
  EXPECT_THAT(r.out, HasSubstr("torso: 5.01 kg (merged links: antenna)"));
}

}  // namespace
}  // namespace orthodyn::cli::testing
