// Built where CMake did not find MuJoCo: Peer/MuJoCo/* are still listed, and each says why it
// does not run.
#include <benchmark/benchmark.h>

#include "mujoco_peer_bench.h"

namespace orthodyn::bench {
namespace {

static_assert(!ORTHODYN_HAVE_MUJOCO, "mujoco_peer_stub.cc is built only where MuJoCo is missing");

void BM_MuJoCoMissing(benchmark::State& bench) {
  bench.SkipWithError(
      "MuJoCo (Debian libmujoco-dev) not found at configure time: " ORTHODYN_MUJOCO_MISSING
      "; install it (.ci/install-deps) and configure again");
}

}  // namespace

void RegisterMuJoCoForwardDynamics(const RobotCase& c) {
  benchmark::RegisterBenchmark(("Peer/MuJoCo/ForwardDynamics/" + c.name).c_str(), BM_MuJoCoMissing);
}

void RegisterMuJoCoStep(const RobotCase& c) {
  benchmark::RegisterBenchmark(("Peer/MuJoCo/Step/" + c.name).c_str(), BM_MuJoCoMissing);
}

}  // namespace orthodyn::bench
