// A scene file (orthodyn/io/scene.h) that loads the example plugin with <plugin> and uses its
// joint type: plugins are loaded before joints are made, and a plugin joint is a tree joint like
// any other, so <state> sets its coordinate.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "orthodyn/io/scene.h"
#include "orthodyn/joints/registry.h"
#include "testing/constraint_residuals.h"

namespace orthodyn {
namespace {

// The nut turned by θ = 0.3 rises by pitch θ / 2π along the screw's z; JointSpace places it from
// the joint's own relative pose, to round-off of unit-sized numbers (1e-15), and the state then
// satisfies the joint's five rows to round-off.
TEST(ScenePlugin, LoadsThePluginAndMakesItsJoint) {
  JointRegistry registry = JointRegistry::WithBuiltins();
  const Scene scene = LoadSceneString(std::string(R"(<scene>
  <plugin library=')") + ORTHODYN_TEST_SCREW_PLUGIN +
                                          R"('/>
  <body name='nut' mass='0.1'><inertia ixx='1e-4' iyy='1e-4' izz='2e-4'/></body>
  <joint name='screw' type='acme.screw' parent='world' child='nut'>
    <param name='pitch' value='0.01'/>
  </joint>
  <state><joint name='screw' q='0.3' v='2'/></state>
</scene>)",
                                      registry, "plugin.xml");
  EXPECT_TRUE(registry.Contains("acme.screw"));
  const double rise = 0.01 * 0.3 / (2.0 * M_PI);
  EXPECT_NEAR(scene.state.a(BodyIndex(0)).z(), rise, 1e-15);
  const testing::ConstraintResidualsAt r = testing::ConstraintResiduals(scene.model, scene.state);
  EXPECT_LT(r.position, 1e-15);
  EXPECT_LT(r.velocity, 1e-14);
}

TEST(ScenePlugin, AJointTypeWithoutItsPluginIsAnError) {
  JointRegistry registry = JointRegistry::WithBuiltins();
  try {
    LoadSceneString(
        "<scene>\n<body name='nut' mass='1'/>\n<joint name='screw' type='acme.screw' "
        "parent='world' child='nut'/>\n</scene>",
        registry, "plugin.xml");
    ADD_FAILURE() << "no exception";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), ::testing::StartsWith(
                              "plugin.xml:3: joint 'screw': unknown joint type 'acme.screw'"));
  }
}

}  // namespace
}  // namespace orthodyn
