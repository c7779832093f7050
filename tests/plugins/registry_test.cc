#include "orthodyn/joints/registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "orthodyn/core/error.h"

namespace orthodyn {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using ::testing::ThrowsMessage;

// A joint with one row Φ = 0 that remembers the spec it was made from.
class DummyJoint final : public Joint {
 public:
  explicit DummyJoint(JointSpec spec) : Joint(std::move(spec)) {}
  std::string_view type_name() const override { return "dummy"; }
  int num_rows() const override { return 1; }

 private:
  void DoCalcResidual(const JointInput&, Eigen::Ref<Eigen::VectorXd> phi) const override {
    phi.setZero();
  }
  void DoCalcJacobian(const JointInput&, Eigen::Ref<Eigen::MatrixXd> G) const override {
    G.setZero();
  }
  void DoCalcGamma(const JointInput&, Eigen::Ref<Eigen::VectorXd> gamma) const override {
    gamma.setZero();
  }
};

SpecJointFactory DummyFactory() {
  return [](const JointSpec& spec) { return std::make_unique<DummyJoint>(spec); };
}

JointSpec Spec(std::string name, std::string type, std::string source = {}) {
  JointSpec spec;
  spec.name = std::move(name);
  spec.type = std::move(type);
  spec.bodies = {kWorld, BodyIndex(0)};
  spec.source = std::move(source);
  return spec;
}

TEST(JointRegistry, StartsEmpty) {
  const JointRegistry registry;
  EXPECT_TRUE(registry.types().empty());
  EXPECT_FALSE(registry.Contains("spherical"));
}

TEST(JointRegistry, CreateCallsTheFactoryRegisteredForTheType) {
  JointRegistry registry;
  registry.Register("dummy", DummyFactory());
  EXPECT_TRUE(registry.Contains("dummy"));
  const std::unique_ptr<Joint> joint = registry.Create(Spec("j1", "dummy"));
  ASSERT_NE(joint, nullptr);
  EXPECT_EQ(joint->name(), "j1");
  EXPECT_EQ(joint->type_name(), "dummy");
  EXPECT_EQ(joint->num_bodies(), 2);
}

TEST(JointRegistry, TypesAreSorted) {
  JointRegistry registry;
  for (const char* type : {"revolute", "acme.gear", "cylindrical", "distance"}) {
    registry.Register(type, DummyFactory());
  }
  EXPECT_THAT(registry.types(), ElementsAre("acme.gear", "cylindrical", "distance", "revolute"));
}

TEST(JointRegistry, RejectsAnEmptyTypeName) {
  JointRegistry registry;
  EXPECT_THAT([&] { registry.Register("", DummyFactory()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("type name is empty")));
  EXPECT_TRUE(registry.types().empty());
}

TEST(JointRegistry, RejectsAnEmptyFactory) {
  JointRegistry registry;
  EXPECT_THAT([&] { registry.Register("dummy", JointFactory()); },
              ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("'dummy'"), HasSubstr("factory is empty"))));
  EXPECT_THAT([&] { registry.Register("dummy", SpecJointFactory()); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("factory is empty")));
  EXPECT_FALSE(registry.Contains("dummy"));
}

TEST(JointRegistry, RejectsADuplicateAndKeepsTheFirstFactory) {
  JointRegistry registry;
  registry.Register("dummy", DummyFactory());
  EXPECT_THAT(
      [&] {
        registry.Register("dummy", [](const JointSpec&) { return std::unique_ptr<Joint>(); });
      },
      ThrowsMessage<std::invalid_argument>(
          AllOf(HasSubstr("'dummy'"), HasSubstr("already registered"))));
  EXPECT_NE(registry.Create(Spec("j1", "dummy")), nullptr);
}

TEST(JointRegistry, PlainNamesNeedNoVendorPrefixOutsideAPlugin) {
  // The vendor prefix is required only while a plugin's entry point runs (plugin_loader_test).
  JointRegistry registry;
  EXPECT_NO_THROW(registry.Register("revolute", DummyFactory()));
}

TEST(JointRegistry, UnknownTypeNamesSourceJointAndTypeAndListsTheRegisteredTypes) {
  JointRegistry registry;
  for (const char* type : {"cylindrical", "acme.gear", "revolute"}) {
    registry.Register(type, DummyFactory());
  }
  EXPECT_THAT(
      [&] { registry.Create(Spec("g1", "acme.gera", "robot.scene:12")); },
      ThrowsMessage<ModelError>(
          AllOf(StartsWith("robot.scene:12: joint 'g1': unknown joint type 'acme.gera'; registered "
                           "types: acme.gear, cylindrical, revolute"),
                HasSubstr("did you mean 'acme.gear'?"))));
}

TEST(JointRegistry, UnknownTypeWithoutSourceStartsWithTheFunction) {
  JointRegistry registry;
  registry.Register("dummy", DummyFactory());
  EXPECT_THAT([&] { registry.Create(Spec("g1", "screw")); },
              ThrowsMessage<ModelError>(AllOf(
                  StartsWith("JointRegistry::Create(): joint 'g1': unknown joint type 'screw'; "
                             "registered types: dummy"),
                  Not(HasSubstr("did you mean")))));
}

TEST(JointRegistry, UnknownTypeInAnEmptyRegistrySaysNone) {
  const JointRegistry registry;
  EXPECT_THAT([&] { registry.Create(Spec("g1", "revolute", "a.scene:3")); },
              ThrowsMessage<ModelError>(HasSubstr("registered types: (none)")));
}

TEST(JointRegistry, AFactoryThatReturnsNullIsABug) {
  JointRegistry registry;
  registry.Register("acme.null", [](const JointSpec&) { return std::unique_ptr<Joint>(); });
  EXPECT_THAT([&] { registry.Create(Spec("n1", "acme.null")); },
              ThrowsMessage<std::logic_error>(
                  AllOf(HasSubstr("joint 'n1'"), HasSubstr("'acme.null'"), HasSubstr("null"))));
}

TEST(JointRegistry, WhatTheFactoryThrowsReachesTheCaller) {
  JointRegistry registry;
  registry.Register("acme.picky", [](const JointSpec& spec) -> std::unique_ptr<Joint> {
    throw ModelError("joint '" + spec.name + "': bad parameter");
  });
  EXPECT_THAT([&] { registry.Create(Spec("p1", "acme.picky")); },
              ThrowsMessage<ModelError>(HasSubstr("joint 'p1': bad parameter")));
}

TEST(JointRegistry, MovesKeepTheTypes) {
  JointRegistry registry;
  registry.Register("dummy", DummyFactory());
  JointRegistry moved(std::move(registry));
  EXPECT_TRUE(moved.Contains("dummy"));
  JointRegistry assigned;
  assigned = std::move(moved);
  EXPECT_NE(assigned.Create(Spec("j1", "dummy")), nullptr);
}

}  // namespace
}  // namespace orthodyn
