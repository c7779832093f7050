// JointRegistry::LoadPlugin() and the entry point ORTHODYN_JOINT_PLUGIN defines, on the example
// acme.screw plugin and on the failure plugins of test_plugin.cc.

#include <dlfcn.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <memory>
#include <string>

#include "orthodyn/core/error.h"
#include "orthodyn/joints/plugin.h"
#include "orthodyn/joints/registry.h"

namespace orthodyn {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using ::testing::ThrowsMessage;

const char* const kScrew = ORTHODYN_TEST_SCREW_PLUGIN;
const char* const kNoEntry = ORTHODYN_TEST_PLUGIN_NO_ENTRY_PATH;
const char* const kWrongAbi = ORTHODYN_TEST_PLUGIN_WRONG_ABI_PATH;
const char* const kUnprefixed = ORTHODYN_TEST_PLUGIN_UNPREFIXED_PATH;

std::string FileName(const char* path) { return std::filesystem::path(path).filename().string(); }

// The message of the PluginError that loading `path` into `registry` throws ("" if none).
std::string LoadError(JointRegistry* registry, const std::string& path) {
  try {
    registry->LoadPlugin(path);
  } catch (const PluginError& e) {
    return e.what();
  }
  return {};
}

// Version 2: JointInput gained reference_positions and Joint IsAngle() and
// velocities_are_position_rates() (continuous joint angles). A change of either must bump it.
TEST(PluginLoader, AbiVersionIsTheContinuousAnglesInterface) {
  EXPECT_EQ(ORTHODYN_PLUGIN_ABI_VERSION, 2);
  EXPECT_EQ(kPluginAbiVersion, 2u);
}

TEST(PluginLoader, LoadsTheScrewPluginAndCreatesItsJoint) {
  JointRegistry registry;
  registry.LoadPlugin(kScrew);
  EXPECT_THAT(registry.types(), ElementsAre("acme.screw"));
  JointSpec spec;
  spec.name = "thread";
  spec.type = "acme.screw";
  spec.bodies = {kWorld, BodyIndex(0)};
  spec.attributes["pitch"] = "0.0025";
  const std::unique_ptr<Joint> joint = registry.Create(spec);
  ASSERT_NE(joint, nullptr);
  EXPECT_EQ(joint->type_name(), "acme.screw");
  EXPECT_EQ(joint->num_rows(), 5);
  EXPECT_FALSE(joint->is_quadratic());
  EXPECT_EQ(joint->num_positions(), 1);
  EXPECT_EQ(joint->num_velocities(), 1);
}

TEST(PluginLoader, SeveralRegistriesLoadTheSamePlugin) {
  JointRegistry first, second;
  first.LoadPlugin(kScrew);
  second.LoadPlugin(kScrew);  // dlopen hands out the same handle; the entry point runs again
  EXPECT_TRUE(first.Contains("acme.screw"));
  EXPECT_TRUE(second.Contains("acme.screw"));
}

TEST(PluginLoader, LoadingTwiceIntoOneRegistryFailsAndLeavesItIntact) {
  JointRegistry registry;
  registry.LoadPlugin(kScrew);
  const std::string message = LoadError(&registry, kScrew);
  EXPECT_THAT(message, AllOf(HasSubstr(FileName(kScrew)), HasSubstr("registration failed"),
                             HasSubstr("'acme.screw' is already registered")));
  EXPECT_THAT(registry.types(), ElementsAre("acme.screw"));
}

TEST(PluginLoader, PluginErrorIsAModelError) {
  JointRegistry registry;
  EXPECT_THROW(registry.LoadPlugin("/nonexistent/libnothing.so"), ModelError);
}

// (d) The failures: each raises PluginError naming the file, with its own message.
TEST(PluginLoader, AFileThatCannotBeOpenedSaysSoWithDlerror) {
  JointRegistry registry;
  const std::string path = "/nonexistent/libacme_missing.so";
  const std::string message = LoadError(&registry, path);
  EXPECT_THAT(message, AllOf(StartsWith("JointRegistry::LoadPlugin(): '" + path + "'"),
                             HasSubstr("cannot open the plugin"),
                             HasSubstr("No such file or directory")));  // dlerror()'s text
  EXPECT_THAT(message, AllOf(Not(HasSubstr("no entry point")), Not(HasSubstr("interface version")),
                             Not(HasSubstr("registration failed"))));
}

TEST(PluginLoader, ALibraryWithoutTheEntryPointSaysSo) {
  JointRegistry registry;
  const std::string message = LoadError(&registry, kNoEntry);
  EXPECT_THAT(message, AllOf(HasSubstr(FileName(kNoEntry)),
                             HasSubstr("no entry point orthodyn_register_joints")));
  EXPECT_THAT(message, AllOf(Not(HasSubstr("cannot open")), Not(HasSubstr("interface version")),
                             Not(HasSubstr("registration failed"))));
  EXPECT_TRUE(registry.types().empty());
}

TEST(PluginLoader, APluginBuiltAgainstAnotherInterfaceVersionIsRefused) {
  JointRegistry registry;
  const std::string message = LoadError(&registry, kWrongAbi);
  EXPECT_THAT(
      message,
      AllOf(HasSubstr(FileName(kWrongAbi)),
            HasSubstr(fmt::format("built against plugin interface version 999, this orthodyn "
                                  "expects {}",
                                  kPluginAbiVersion))));
  EXPECT_THAT(message, AllOf(Not(HasSubstr("cannot open")), Not(HasSubstr("no entry point")),
                             Not(HasSubstr("registration failed"))));
  // The entry point refused before registering anything.
  EXPECT_FALSE(registry.Contains("test.wrong_abi"));
}

TEST(PluginLoader, AFailedRegistrationQuotesThePluginAndRollsBack) {
  JointRegistry registry;
  registry.LoadPlugin(kScrew);
  const std::string message = LoadError(&registry, kUnprefixed);
  EXPECT_THAT(message, AllOf(HasSubstr(FileName(kUnprefixed)), HasSubstr("registration failed"),
                             HasSubstr("'unprefixed'"), HasSubstr("no vendor prefix"),
                             HasSubstr("'vendor.name'")));
  EXPECT_THAT(message, AllOf(Not(HasSubstr("cannot open")), Not(HasSubstr("no entry point")),
                             Not(HasSubstr("interface version"))));
  // All or nothing: "test.first", registered before the failure, is gone; earlier types stay.
  EXPECT_THAT(registry.types(), ElementsAre("acme.screw"));
  // Outside the plugin the vendor-prefix rule does not apply.
  EXPECT_NO_THROW(
      registry.Register("unprefixed", [](const JointSpec&) { return std::unique_ptr<Joint>(); }));
}

// The handshake of the entry point itself, called as the loader does.
class EntryPoint : public ::testing::Test {
 protected:
  PluginEntryPoint Open(const char* path) {
    void* handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);  // never closed, like LoadPlugin
    EXPECT_NE(handle, nullptr) << dlerror();
    void* symbol = handle != nullptr ? dlsym(handle, ORTHODYN_PLUGIN_ENTRY_POINT_NAME) : nullptr;
    EXPECT_NE(symbol, nullptr);
    return reinterpret_cast<PluginEntryPoint>(symbol);
  }
  std::array<char, 256> error_{};
};

TEST_F(EntryPoint, ReturnsItsOwnVersionOnMismatchAndRegistersNothing) {
  const PluginEntryPoint entry = Open(kScrew);
  ASSERT_NE(entry, nullptr);
  JointRegistry registry;
  EXPECT_EQ(entry(&registry, kPluginAbiVersion + 1, error_.data(), error_.size()),
            static_cast<int>(kPluginAbiVersion));
  EXPECT_THAT(std::string(error_.data()),
              HasSubstr(fmt::format("interface version {}, loader expects {}", kPluginAbiVersion,
                                    kPluginAbiVersion + 1)));
  EXPECT_TRUE(registry.types().empty());
}

TEST_F(EntryPoint, ReturnsNegativeForANullRegistry) {
  const PluginEntryPoint entry = Open(kScrew);
  ASSERT_NE(entry, nullptr);
  EXPECT_LT(entry(nullptr, kPluginAbiVersion, error_.data(), error_.size()), 0);
  EXPECT_THAT(std::string(error_.data()), HasSubstr("registry is null"));
}

TEST_F(EntryPoint, TruncatesItsMessageToTheBuffer) {
  const PluginEntryPoint entry = Open(kWrongAbi);
  ASSERT_NE(entry, nullptr);
  JointRegistry registry;
  std::array<char, 8> small{};
  small.fill('x');
  EXPECT_EQ(entry(&registry, kPluginAbiVersion, small.data(), small.size()), 999);
  EXPECT_EQ(std::string(small.data()).size(), small.size() - 1);    // NUL-terminated
  EXPECT_EQ(entry(&registry, kPluginAbiVersion, nullptr, 0), 999);  // no buffer: no message
}

TEST_F(EntryPoint, ReturnsZeroAfterRegistering) {
  const PluginEntryPoint entry = Open(kScrew);
  ASSERT_NE(entry, nullptr);
  JointRegistry registry;
  EXPECT_EQ(entry(&registry, kPluginAbiVersion, error_.data(), error_.size()), 0);
  EXPECT_TRUE(registry.Contains("acme.screw"));
}

}  // namespace
}  // namespace orthodyn
