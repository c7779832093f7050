// Test plugins for the failure cases of JointRegistry::LoadPlugin(); tests/plugins/CMakeLists.txt
// builds this file three ways.

#include <memory>

#include "orthodyn/joints/plugin.h"

#if defined(ORTHODYN_TEST_PLUGIN_NO_ENTRY)

// A shared library, but not an orthodyn plugin: it exports a function of another name.
extern "C" ORTHODYN_PLUGIN_EXPORT int not_an_orthodyn_plugin() { return 42; }

#elif defined(ORTHODYN_TEST_PLUGIN_UNPREFIXED)

// Registers one valid type, then one without a vendor prefix, which throws: the loader must
// remove the first again.
ORTHODYN_JOINT_PLUGIN(registry) {
  const auto none = [](const orthodyn::JointSpec&) { return std::unique_ptr<orthodyn::Joint>(); };
  registry.Register("test.first", none);
  registry.Register("unprefixed", none);
}

#else

// Compiled with ORTHODYN_INTERNAL_TEST_PLUGIN_ABI_VERSION: the loader must refuse it before this
// body runs.
ORTHODYN_JOINT_PLUGIN(registry) {
  registry.Register("test.wrong_abi",
                    [](const orthodyn::JointSpec&) { return std::unique_ptr<orthodyn::Joint>(); });
}

#endif
