#pragma once

#include <cstdint>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "orthodyn/core/state.h"
#include "orthodyn/export.h"
#include "orthodyn/solvers/integrator_stats.h"
#include "orthodyn/solvers/rattle.h"
#include "orthodyn/solvers/workspace.h"

namespace orthodyn {

class Model;

/// Runs one run of a batch on the worker that took it.
using BatchRunFunction = std::function<void(int run)>;

/// Runs run 0 … num_runs − 1, each exactly once, on up to `num_threads` threads (MuJoCo's shape:
/// the data, not the model, is per thread). Each thread first calls make_worker(worker) with its
/// own index 0 … T − 1 to set up what it needs (an integrator, a Robot: whatever must not be
/// shared), then takes the next run from a shared counter until none is left, so a slow run does
/// not hold up the runs behind it. Worker 0 is the calling thread; T = 1 starts no thread.
///
/// Which worker runs which run depends on timing; a run whose result depends only on its index (a
/// worker that keeps nothing from one run to the next) makes the batch's results independent of
/// T. make_worker and the functions it returns are called concurrently from different threads.
///
/// An exception from a run is caught and kept for that run; the other runs go on. An exception
/// from make_worker stops that worker before it takes a run; the other workers take its share, and
/// only if every worker failed does each run get the first worker's exception.
///
/// @param num_threads 0: std::thread::hardware_concurrency(); never more threads than runs.
/// @return one entry per run: null, or what that run threw.
/// @throws std::invalid_argument for num_runs < 0 or num_threads < 0.
ORTHODYN_EXPORT std::vector<std::exception_ptr> ForEachRun(
    int num_runs, int num_threads, const std::function<BatchRunFunction(int worker)>& make_worker);

/// The threads ForEachRun starts for `num_runs` runs when asked for `num_threads` (0: the
/// hardware's concurrency, at least 1): min(that, num_runs).
ORTHODYN_EXPORT int BatchThreadCount(int num_runs, int num_threads);

/// What every run of RunBatch does.
struct BatchOptions {
  double duration = 1.0;  ///< simulated time of each run, s
  /// RATTLE step, s. A duration that is not a multiple of h (to 1e-9 relative) ends with one
  /// shorter step, so every run ends at t0 + duration.
  double h = 1e-3;
  int num_threads = 0;  ///< 0: the hardware's concurrency; never more than the runs
  RattleOptions rattle;
  WorkspaceOptions workspace;
};

/// One run's outcome.
struct BatchRun {
  /// The final state; for a failed run the last one reached (as Rattle::Step leaves it), or no
  /// bodies at all if the run failed before it had a state.
  State state{0};
  IntegratorStats stats;
  std::int64_t steps = 0;    ///< Rattle::Step calls completed
  std::exception_ptr error;  ///< what the run threw; null if it finished
  std::string message;       ///< error's what() ("" if it finished)

  bool ok() const { return error == nullptr; }
};

struct ORTHODYN_EXPORT BatchResult {
  std::vector<BatchRun> runs;  ///< run i at index i
  int num_threads = 0;         ///< threads used (BatchThreadCount)
  double wall_seconds = 0.0;   ///< the whole batch, threads started and joined
  double cpu_seconds = 0.0;    ///< the process's CPU time over the batch, all threads

  int num_failed() const;
};

/// Simulates `num_runs` runs of one Model with RATTLE on BatchOptions::num_threads threads: each
/// thread has its own Rattle (Workspace, factor), the Model is shared and only read. Run i starts
/// from initial_state(i) and takes the steps of BatchOptions from its t; its result depends on i
/// alone, so it is bitwise the same for every thread count and the same as running that state
/// alone with a new Rattle(model, options.rattle, options.workspace).
///
/// initial_state is called from the worker threads, concurrently; it must not touch shared mutable
/// data. CHOLMOD's supernodal factors call BLAS: with a multithreaded BLAS (OpenBLAS rather than
/// Debian's reference BLAS) set it to one thread (OPENBLAS_NUM_THREADS=1), or each run starts
/// threads of its own on cores the batch already uses. A run that throws (NumericalError from a
/// step, StateError from a bad initial state, or initial_state itself) is recorded in its BatchRun,
/// and the other runs go on.
///
/// @code
///   BatchOptions options;
///   options.duration = 0.2;
///   const BatchResult batch = RunBatch(model, 8, [&](int i) { return InitialState(model, i); },
///                                      options);
///   for (size_t i = 0; i < batch.runs.size(); ++i)
///     if (!batch.runs[i].ok()) std::cerr << "run " << i << ": " << batch.runs[i].message << "\n";
/// @endcode
///
/// @throws std::invalid_argument naming the argument for num_runs < 0, num_threads < 0, a duration
///   or h that is not positive and finite, h > duration, or more than 10¹² steps per run.
ORTHODYN_EXPORT BatchResult RunBatch(const Model& model, int num_runs,
                                     const std::function<State(int run)>& initial_state,
                                     const BatchOptions& options = {});

/// The same for a list of initial states: run i starts from initial_states[i].
ORTHODYN_EXPORT BatchResult RunBatch(const Model& model, const std::vector<State>& initial_states,
                                     const BatchOptions& options = {});

}  // namespace orthodyn
