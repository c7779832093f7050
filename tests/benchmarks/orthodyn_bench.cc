// orthodyn-bench: timings, never pass/fail. Run: ./orthodyn-bench [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/rattle.h"
#include "orthodyn/solvers/workspace.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

Model HeavyTop() {
  ModelBuilder builder;
  const BodyIndex top =
      builder.AddBody(Body("top", 2.0, Vec3(0.0, 0.0, 0.4), Vec3(0.3, 0.3, 0.5).asDiagonal()));
  builder.AddJoint(testing::Spherical("pivot", kWorld, top, Vec3::Zero(), Vec3::Zero()));
  builder.SetGravity(Vec3(0.0, 0.0, -9.81));
  return std::move(builder).Build();
}

State SpinningTop(const Model& model) {
  State s(model);
  s.SetBody(BodyIndex(0), ExpSkew(Vec3(0.3, 0.0, 0.0)), Vec3::Zero(), Vec3(0.1, 0.2, 20.0),
            Vec3::Zero(), VelocityFrame::kBodyAxes);
  return s;
}

// One body on a spherical joint: factorization of S (3 × 3) with CHOLMOD and one solve.
void BM_BodyForwardDynamics(benchmark::State& bench) {
  const Model model = HeavyTop();
  const State s = SpinningTop(model);
  Workspace ws(model);
  for (auto _ : bench) {
    CalcForwardDynamics(model, s, &ws);
    benchmark::DoNotOptimize(ws.xddot.data());
  }
}
BENCHMARK(BM_BodyForwardDynamics)->Name("Body/ForwardDynamics");

void BM_BodyRattleStep(benchmark::State& bench) {
  const Model model = HeavyTop();
  State s = SpinningTop(model);
  Rattle rattle(model);
  for (auto _ : bench) {
    rattle.Step(&s, 1e-3);
    benchmark::DoNotOptimize(s.x.data());
  }
  bench.counters["newton_per_step"] =
      static_cast<double>(rattle.stats().newton_iterations) / static_cast<double>(rattle.stats().steps);
}
BENCHMARK(BM_BodyRattleStep)->Name("Body/RattleStep");

// A free body: no joint rows, so no CHOLMOD at all (DESIGN §6).
void BM_FreeBodyRattleStep(benchmark::State& bench) {
  const Model model = testing::SingleBody(Body("brick", 1.3, Vec3::Zero(), Vec3(1, 2, 2.6).asDiagonal()));
  State s(model);
  s.SetBody(BodyIndex(0), Mat3::Identity(), Vec3::Zero(), Vec3(0.4, 1.1, -0.7), Vec3::Zero());
  Rattle rattle(model);
  for (auto _ : bench) {
    rattle.Step(&s, 1e-3);
    benchmark::DoNotOptimize(s.x.data());
  }
}
BENCHMARK(BM_FreeBodyRattleStep)->Name("FreeBody/RattleStep");

}  // namespace
}  // namespace orthodyn

BENCHMARK_MAIN();
