// JointSpec's typed attributes: whole-value parsing and messages that name the joint's source.

#include "orthodyn/core/joint_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "orthodyn/core/error.h"

namespace orthodyn {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

JointSpec GearSpec() {
  JointSpec spec;
  spec.name = "gear";
  spec.source = "robot.urdf:12";
  spec.attributes = {{"ratio", " 1.5 "}, {"teeth", "42"},  {"axis", "0 0.6  0.8"},
                     {"bad", "1.5x"},    {"inf", "inf"},   {"short", "1 2"},
                     {"frac", "4.2"},    {"name", "motor"}};
  return spec;
}

TEST(JointSpecAttributes, ParseWholeValues) {
  const JointSpec spec = GearSpec();
  EXPECT_EQ(spec.Label(), "robot.urdf:12: joint 'gear'");
  EXPECT_TRUE(spec.HasAttribute("ratio"));
  EXPECT_FALSE(spec.HasAttribute("offset"));
  EXPECT_EQ(spec.DoubleAttribute("ratio"), 1.5);
  EXPECT_EQ(spec.DoubleAttribute("offset", -0.25), -0.25);
  EXPECT_EQ(spec.IntAttribute("teeth"), 42);
  EXPECT_EQ(spec.IntAttribute("missing", 7), 7);
  EXPECT_EQ(spec.Vec3Attribute("axis"), Vec3(0, 0.6, 0.8));
  EXPECT_EQ(spec.StringAttribute("name"), "motor");
  EXPECT_EQ(spec.StringAttribute("other", "none"), "none");
}

TEST(JointSpecAttributes, BadValuesNameTheJointTheKeyAndTheText) {
  const JointSpec spec = GearSpec();
  EXPECT_THAT([&] { spec.DoubleAttribute("bad"); },
              ThrowsMessage<ModelError>(HasSubstr(
                  "robot.urdf:12: joint 'gear': attribute 'bad' = '1.5x': not a number")));
  EXPECT_THAT([&] { spec.DoubleAttribute("inf"); },
              ThrowsMessage<ModelError>(HasSubstr("attribute 'inf' = 'inf': not finite")));
  EXPECT_THAT([&] { spec.IntAttribute("frac"); },
              ThrowsMessage<ModelError>(HasSubstr("attribute 'frac' = '4.2': not an integer")));
  EXPECT_THAT([&] { spec.Vec3Attribute("short"); },
              ThrowsMessage<ModelError>(HasSubstr("'short' = '1 2': expected three numbers")));
  EXPECT_THAT([&] { spec.Vec3Attribute("bad"); },
              ThrowsMessage<ModelError>(HasSubstr("'bad' = '1.5x': '1.5x' is not a number")));
  EXPECT_THAT([&] { spec.DoubleAttribute("missing"); },
              ThrowsMessage<ModelError>(
                  HasSubstr("robot.urdf:12: joint 'gear': missing attribute 'missing'")));
  // a fallback does not hide a bad value
  EXPECT_THAT([&] { spec.DoubleAttribute("bad", 1.0); },
              ThrowsMessage<ModelError>(HasSubstr("not a number")));
}

}  // namespace
}  // namespace orthodyn
