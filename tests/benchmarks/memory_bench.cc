// Memory/Chain/100000: the memory a simulation of a 10⁵-body revolute chain takes, per body. One
// iteration builds the chain (testing/revolute_chain.h), a State and a Rattle (its Workspace:
// buffers, KKT structure, CHOLMOD's symbolic analysis), runs one CalcForwardDynamics on the
// Rattle's Workspace and one RATTLE step.
//
// peak_bytes_per_body: the rise of the resident set's high-water mark (VmHWM, reset through
// /proc/self/clear_refs) over the resident set before the model was built, transients of the
// build included. The other counters are live heap bytes (glibc's mallinfo2: in-use chunks plus
// mmapped blocks), which count what each stage keeps, however malloc lays it out:
//   model_bytes_per_body        the Model (bodies, joints, names, force elements)
//   model_bodies_bytes_per_body a Model of the same bodies and no joints, built separately
//   state_bytes_per_body        a State (x, ẋ, reference positions)
//   rattle_bytes_per_body       Rattle's construction: Workspace buffers, KKT structure, the
//                               symbolic factor
//   structure_bytes_per_body    of which the KKT structure (MakeKktStructure, built separately)
//   dynamics_bytes_per_body     what the first CalcForwardDynamics adds (CHOLMOD's numeric factor)
//   step_bytes_per_body         what the first RATTLE step adds
//   live_bytes_per_body         all of it after the step
// Where inside a stage the bytes go (per allocation site, CHOLMOD's own included):
//   heaptrack ./orthodyn-bench --benchmark_filter=Memory
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/revolute.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/kkt_structure.h"
#include "orthodyn/solvers/rattle.h"
#include "orthodyn/solvers/workspace.h"
#include "testing/revolute_chain.h"

namespace orthodyn {
namespace {

// A line "Key:   1234 kB" of /proc/self/status, in bytes; 0 if there is none.
double ProcStatusBytes(const std::string& key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) == 0) return 1024.0 * std::stod(line.substr(key.size() + 1));
  }
  return 0.0;
}

// Sets VmHWM to the current VmRSS (Linux ≥ 4.0), so that earlier benchmarks' peaks do not count.
bool ResetPeakResident() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

double LiveHeapBytes() {
  const struct mallinfo2 info = mallinfo2();
  return static_cast<double>(info.uordblks + info.hblkhd);
}

void BM_MemoryChain(benchmark::State& bench) {
  const int n = static_cast<int>(bench.range(0));
  const double per_body = 1.0 / n;
  for (auto _ : bench) {
    // bodies without joints, for the split of the Model's bytes
    double bodies_bytes = 0.0;
    {
      malloc_trim(0);
      const double before = LiveHeapBytes();
      ModelBuilder builder;
      for (int i = 0; i < n; ++i) {
        builder.AddBody(Body("link" + std::to_string(i), 0.2, Vec3(0, 0, -0.05),
                             Vec3(1.7e-4, 1.7e-4, 1e-5).asDiagonal()));
      }
      const Model bodies = std::move(builder).Build();
      bodies_bytes = LiveHeapBytes() - before;
      benchmark::DoNotOptimize(&bodies);
    }

    // Return what earlier benchmarks freed, so that the resident set starts from what is live.
    malloc_trim(0);
    const double rss0 = ProcStatusBytes("VmRSS");
    const bool peak_reset = ResetPeakResident();
    const double heap0 = LiveHeapBytes();

    const Model model = testing::RevoluteChain(n);
    const double heap_model = LiveHeapBytes();
    State s = testing::DisplacedChain(model);
    const double heap_state = LiveHeapBytes();
    Rattle rattle(model);
    const double heap_rattle = LiveHeapBytes();
    CalcForwardDynamics(model, s, &rattle.workspace());
    benchmark::DoNotOptimize(rattle.workspace().xddot.data());
    const double heap_dynamics = LiveHeapBytes();
    rattle.Step(&s, 1e-3);
    benchmark::DoNotOptimize(s.x.data());
    const double heap_step = LiveHeapBytes();
    const double peak = ProcStatusBytes("VmHWM");

    double structure_bytes = 0.0;
    {
      const double before = LiveHeapBytes();
      const std::shared_ptr<const KktStructure> structure = MakeKktStructure(model);
      structure_bytes = LiveHeapBytes() - before;
    }
    bench.counters["peak_bytes_per_body"] = (peak - rss0) * per_body;
    bench.counters["peak_reset"] = peak_reset ? 1 : 0;  // 0: VmHWM may be an earlier peak
    bench.counters["model_bytes_per_body"] = (heap_model - heap0) * per_body;
    bench.counters["model_bodies_bytes_per_body"] = bodies_bytes * per_body;
    bench.counters["state_bytes_per_body"] = (heap_state - heap_model) * per_body;
    bench.counters["rattle_bytes_per_body"] = (heap_rattle - heap_state) * per_body;
    bench.counters["structure_bytes_per_body"] = structure_bytes * per_body;
    bench.counters["dynamics_bytes_per_body"] = (heap_dynamics - heap_rattle) * per_body;
    bench.counters["step_bytes_per_body"] = (heap_step - heap_dynamics) * per_body;
    bench.counters["live_bytes_per_body"] = (heap_step - heap0) * per_body;
    bench.counters["sizeof_Body"] = sizeof(Body);
    bench.counters["sizeof_RevoluteJoint"] = sizeof(RevoluteJoint);
  }
}
BENCHMARK(BM_MemoryChain)
    ->Name("Memory/Chain")
    ->Arg(100000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace orthodyn
