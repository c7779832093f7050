// orthodyn-bench: timings, never pass/fail. Run: ./orthodyn-bench [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>

#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/rattle.h"
#include "orthodyn/solvers/workspace.h"
#include "testing/revolute_chain.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

using testing::DisplacedChain;
using testing::HeavyTop;
using testing::RevoluteChain;
using testing::SpinningTop;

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
  bench.counters["newton_per_step"] = static_cast<double>(rattle.stats().newton_iterations) /
                                      static_cast<double>(rattle.stats().steps);
}
BENCHMARK(BM_BodyRattleStep)->Name("Body/RattleStep");

// A free body: no joint rows, so no CHOLMOD at all (DESIGN §6).
void BM_FreeBodyRattleStep(benchmark::State& bench) {
  const Model model =
      testing::SingleBody(Body("brick", 1.3, Vec3::Zero(), Vec3(1, 2, 2.6).asDiagonal()));
  State s(model);
  s.SetBody(BodyIndex(0), Mat3::Identity(), Vec3::Zero(), Vec3(0.4, 1.1, -0.7), Vec3::Zero());
  Rattle rattle(model);
  for (auto _ : bench) {
    rattle.Step(&s, 1e-3);
    benchmark::DoNotOptimize(s.x.data());
  }
}
BENCHMARK(BM_FreeBodyRattleStep)->Name("FreeBody/RattleStep");

// Every chain benchmark runs 10 to 10⁵ bodies, the range over which the cost per body is to stay
// flat.
void ChainSizes(benchmark::internal::Benchmark* b) {
  for (int n : {10, 100, 1000, 10000, 100000}) b->Arg(n);
  b->Unit(benchmark::kMicrosecond);
}

// Chain/ForwardDynamics/N with the Schur complement's factorization as kAuto chooses it, and
// Chain/ForwardDynamics/{cholmod,simplicial,block_tree}/N forced each way: where kAuto's rule
// comes from.
void BM_ChainForwardDynamicsBy(benchmark::State& bench, SchurFactorization factorization) {
  const Model model = RevoluteChain(static_cast<int>(bench.range(0)));
  const State s = DisplacedChain(model);
  WorkspaceOptions options;
  options.schur_factorization = factorization;
  Workspace ws(model, options);
  for (auto _ : bench) {
    CalcForwardDynamics(model, s, &ws);
    benchmark::DoNotOptimize(ws.xddot.data());
  }
  // seconds per body and call (printed with an SI prefix: 150n = 150 ns)
  bench.counters["time_per_body"] = benchmark::Counter(
      static_cast<double>(bench.range(0)),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_ChainForwardDynamicsBy, automatic, SchurFactorization::kAuto)
    ->Name("Chain/ForwardDynamics")
    ->Apply(ChainSizes);

BENCHMARK_CAPTURE(BM_ChainForwardDynamicsBy, cholmod, SchurFactorization::kCholmod)
    ->Name("Chain/ForwardDynamics/cholmod")
    ->Apply(ChainSizes);
BENCHMARK_CAPTURE(BM_ChainForwardDynamicsBy, simplicial, SchurFactorization::kSimplicial)
    ->Name("Chain/ForwardDynamics/simplicial")
    ->Apply(ChainSizes);
BENCHMARK_CAPTURE(BM_ChainForwardDynamicsBy, block_tree, SchurFactorization::kBlockTree)
    ->Name("Chain/ForwardDynamics/block_tree")
    ->Apply(ChainSizes);

// The first step of a run also checks the initial state against the constraints (one
// factorization, which that step then reuses); it is timed apart, as first_step_time. Timed are
// steps kStartSteps to kStartSteps + kWindowSteps of runs from the displaced chain, restarted
// untimed between windows, so that every size measures the same stretch of motion: a long run
// at 10 bodies would otherwise average over seconds of a falling chain whose links speed up,
// against a few steps at 10⁵ bodies. The steps before the window fill the predictor's history
// (StepExtrapolation: its order grows by one per step), as in any run past its start.
void BM_ChainRattleStep(benchmark::State& bench) {
  constexpr int kStartSteps = 10, kWindowSteps = 100;
  constexpr double h = 1e-3;
  const Model model = RevoluteChain(static_cast<int>(bench.range(0)));
  const State initial = DisplacedChain(model);
  State s = initial;
  Rattle rattle(model);
  const auto first_start = std::chrono::steady_clock::now();
  rattle.Step(&s, h);
  bench.counters["first_step_time"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - first_start).count();
  for (int n = 1; n < kStartSteps; ++n) rattle.Step(&s, h);
  IntegratorStats window_start = rattle.stats();
  std::int64_t newton_iterations = 0, steps = 0;
  const auto end_window = [&] {
    newton_iterations += rattle.stats().newton_iterations - window_start.newton_iterations;
    steps += rattle.stats().steps - window_start.steps;
  };
  int steps_in_window = 0;
  for (auto _ : bench) {
    rattle.Step(&s, h);
    benchmark::DoNotOptimize(s.x.data());
    if (++steps_in_window == kWindowSteps) {
      bench.PauseTiming();
      end_window();
      s = initial;
      rattle.Restart();
      for (int n = 0; n < kStartSteps; ++n) rattle.Step(&s, h);
      window_start = rattle.stats();
      steps_in_window = 0;
      bench.ResumeTiming();
    }
  }
  end_window();
  // seconds per body and call (printed with an SI prefix: 150n = 150 ns)
  bench.counters["time_per_body"] = benchmark::Counter(
      static_cast<double>(bench.range(0)),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  bench.counters["newton_per_step"] = static_cast<double>(newton_iterations) /
                                      static_cast<double>(std::max<std::int64_t>(1, steps));
}
BENCHMARK(BM_ChainRattleStep)->Name("Chain/RattleStep")->Apply(ChainSizes);

}  // namespace
}  // namespace orthodyn

BENCHMARK_MAIN();
