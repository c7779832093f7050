// A plugin author's test, against the installed package: a joint plugin built with the installed
// orthodyn_add_joint_plugin(), loaded from its file and put through the installed conformance
// suite (orthodyn::testing). The suite's checks carry their own tolerances.

#include <gtest/gtest.h>
#include <orthodyn/core/joint.h>
#include <orthodyn/joints/registry.h>
#include <orthodyn/testing/joint_conformance.h>

#include <memory>

namespace {

TEST(InstalledPackage, APluginBuiltWithTheInstalledFunctionPassesTheConformanceSuite) {
  orthodyn::JointRegistry registry;
  registry.LoadPlugin(ORTHODYN_CONSUMER_PLUGIN_PATH);
  orthodyn::JointSpec spec;
  spec.name = "thread";
  spec.type = "acme.screw";
  spec.attributes["pitch"] = "0.02";
  const orthodyn::testing::JointConformanceReport report = orthodyn::testing::ExpectJointConforms(
      [&registry](const orthodyn::JointSpec& s) { return registry.Create(s); }, spec);
  // A joint with coordinates runs the coordinate checks too.
  EXPECT_EQ(report.checks.count("bias_traj"), 1u);
}

}  // namespace
