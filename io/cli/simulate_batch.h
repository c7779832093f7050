#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "robot_setup.h"

namespace orthodyn::cli {

struct SimulateArguments;
struct StepPlan;

/// The largest perturbation of a coordinate of q0 in `simulate --batch` (rad or m).
inline constexpr double kBatchPerturbation = 1e-3;

/// A count given on the command line (--batch, --threads): decimal digits only, at least 1.
/// @throws BadInput naming the flag for anything else (0, a sign, a fraction, not a number, more
///   than 2³¹ − 1), e.g. "--batch: expected a positive whole number (runs), got '2.5'".
int ParseCount(std::string_view text, std::string_view flag, std::string_view what);

/// Run i's initial q: q0 itself for run 0, else q0 + δ with every δ_k uniform in
/// ±kBatchPerturbation, drawn from a SplitMix64 sequence seeded by i — the same numbers on every
/// machine and for every thread count.
Eigen::VectorXd PerturbedPositions(const Eigen::VectorXd& q0, int run);

/// What one run of a batch ended with.
struct BatchRunOutcome {
  /// kExitOk, or the exit status RunReportingErrors gives the exception the run ended with.
  int status = 0;
  std::string message;  ///< the exception's what(); "" when the run finished
  std::int64_t steps = 0;
  double t = 0.0;     ///< the time reached
  Eigen::VectorXd q;  ///< the last q (URDF order)
  IntegratorStats stats;
  EnergyBalance energy;
};

struct BatchOutcome {
  std::vector<BatchRunOutcome> runs;  ///< run i at index i
  int threads = 0;                    ///< threads used
  double cpu = 0.0, wall = 0.0;       ///< process CPU and wall seconds of the batch
};

/// N runs of the loaded robot on `threads` threads (0: the hardware's concurrency): one Robot
/// per thread, the calling thread's is `robot`, the others load theirs from args.robot on their
/// own thread. Run i sets PerturbedPositions(q0, i), v0 and the base state and takes plan's steps;
/// its outcome depends on i alone. Prints nothing.
BatchOutcome SimulateBatch(const SimulateArguments& args, const StepPlan& plan,
                           const BaseState& base, Robot robot, const Eigen::VectorXd& q0,
                           const Eigen::VectorXd& v0, int runs, int threads);

/// `simulate --batch N`: N runs of the loaded robot on `threads` threads (one Robot each; the
/// calling thread's is `robot`, the others load their own), run i from PerturbedPositions(q0, i),
/// v0 and the base state; then the batch summary on stdout.
/// @return kExitOk; kExitNumericalFailure when a run failed with NumericalError; the status
///   RunReportingErrors gives another exception when a run failed with one (stderr names the
///   first failed run, the summary every one).
int RunSimulateBatch(const SimulateArguments& args, const StepPlan& plan, const BaseState& base,
                     Robot robot, const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, int runs,
                     int threads);

}  // namespace orthodyn::cli
