#include "orthodyn/core/model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "orthodyn/core/error.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/joints/registry.h"

namespace orthodyn {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

JointSpec Revolute(std::string name, BodyIndex parent, BodyIndex child) {
  JointSpec spec;
  spec.name = std::move(name);
  spec.type = "revolute";
  spec.bodies = {parent, child};
  return spec;
}

TEST(ModelBuilder, RejectsAJointOnAnUnknownBody) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  const BodyIndex a = builder.AddBody(Body("a", 1.0, Vec3::Zero(), Mat3::Identity()));
  EXPECT_THAT([&] { builder.AddJoint(registry.Create(Revolute("elbow", a, BodyIndex(7)))); },
              ThrowsMessage<ModelError>(HasSubstr("joint 'elbow': unknown body index 7")));
}

TEST(ModelBuilder, RejectsAJointWhoseParentIsItsChild) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  const BodyIndex a = builder.AddBody(Body("a", 1.0, Vec3::Zero(), Mat3::Identity()));
  EXPECT_THAT([&] { builder.AddJoint(registry.Create(Revolute("knee", a, a))); },
              ThrowsMessage<ModelError>(HasSubstr("joint 'knee': connects body 'a' to itself")));
}

TEST(ModelBuilder, RejectsDuplicateNames) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  const BodyIndex a = builder.AddBody(Body("a", 1.0, Vec3::Zero(), Mat3::Identity()));
  EXPECT_THAT([&] { builder.AddBody(Body("a", 2.0, Vec3::Zero(), Mat3::Identity())); },
              ThrowsMessage<ModelError>(HasSubstr("body 'a': a body of that name exists already")));
  builder.AddJoint(registry.Create(Revolute("hip", kWorld, a)));
  EXPECT_THAT([&] { builder.AddJoint(registry.Create(Revolute("hip", kWorld, a))); },
              ThrowsMessage<ModelError>(HasSubstr("joint 'hip': a joint of that name exists")));
}

TEST(ModelBuilder, UnknownJointTypeListsTheRegisteredTypes) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  JointSpec spec = Revolute("g1", kWorld, BodyIndex(0));
  spec.type = "acme.gera";
  spec.source = "robot.scene:12";
  EXPECT_THAT([&] { registry.Create(spec); },
              ThrowsMessage<ModelError>(HasSubstr("robot.scene:12: joint 'g1': unknown joint type "
                                                  "'acme.gera'")));
}

TEST(JointSpace, RejectsACycleOfTreeJoints) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  const BodyIndex a = builder.AddBody(Body("a", 1.0, Vec3::Zero(), Mat3::Identity()));
  const BodyIndex b = builder.AddBody(Body("b", 1.0, Vec3::Zero(), Mat3::Identity()));
  builder.AddJoint(registry.Create(Revolute("ab", a, b)));
  builder.AddJoint(registry.Create(Revolute("ba", b, a)));
  const Model model = std::move(builder).Build();
  EXPECT_THAT([&] { JointSpace space(model); },
              ThrowsMessage<ModelError>(HasSubstr("joints 'ba', 'ab' form a cycle")));
}

TEST(JointSpace, NamesABodyThatNoJointPlaces) {
  ModelBuilder builder;
  builder.AddBody(Body("floating", 1.0, Vec3::Zero(), Mat3::Identity()));
  const Model model = std::move(builder).Build();
  EXPECT_THAT(
      [&] { JointSpace space(model); },
      ThrowsMessage<ModelError>(HasSubstr("body 'floating' is not the child of any joint")));
}

TEST(Model, BodyAndJointCheckTheirIndex) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  const BodyIndex a = builder.AddBody(Body("a", 1.0, Vec3::Zero(), Mat3::Identity()));
  builder.AddJoint(registry.Create(Revolute("hinge", kWorld, a)));
  const Model model = std::move(builder).Build();
  EXPECT_EQ(model.body(a).name(), "a");
  EXPECT_THAT([&] { model.body(BodyIndex(3)); },
              ThrowsMessage<std::out_of_range>(HasSubstr(
                  "Model::body(): body index 3 is out of range: the model has 1 bodies")));
  EXPECT_THAT([&] { model.body(kWorld); },
              ThrowsMessage<std::out_of_range>(HasSubstr("kWorld is not a body")));
  EXPECT_THAT([&] { model.joint(JointIndex(1)); },
              ThrowsMessage<std::out_of_range>(HasSubstr(
                  "Model::joint(): joint index 1 is out of range: the model has 1 joints")));
  EXPECT_THROW(model.joint(JointIndex(-2)), std::out_of_range);
}

}  // namespace
}  // namespace orthodyn
