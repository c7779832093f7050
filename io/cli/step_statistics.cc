#include "step_statistics.h"

#include <fmt/format.h>

namespace orthodyn::cli {

void AppendStepStatistics(const IntegratorStats& stats, std::string* out) {
  const double per_step = stats.steps > 0 ? static_cast<double>(stats.newton_iterations) /
                                                static_cast<double>(stats.steps)
                                          : 0.0;
  *out += fmt::format("newton iterations per step: {:.4g}\n", per_step);
  *out += fmt::format("factorizations: {}\n", stats.numeric_factorizations);
  *out += fmt::format(
      "rejected steps: {} (Newton did not converge {}, factorization failed {}, not finite {}, "
      "error above tolerance {})\n",
      stats.rejected_steps, stats.rejected_newton, stats.rejected_factorization,
      stats.rejected_not_finite, stats.rejected_error);
  *out += fmt::format("integrator steps: {} (h from {:.3g} to {:.3g} s)\n", stats.steps,
                      stats.min_step, stats.max_step);
  if (stats.initial_position_correction > 0.0 || stats.initial_velocity_correction > 0.0) {
    *out += fmt::format(
        "initial state projected onto the constraints: position correction {:.3g}, velocity "
        "correction {:.3g} (max |Phi| {:.3g}, max |G xdot| {:.3g} before)\n",
        stats.initial_position_correction, stats.initial_velocity_correction,
        stats.initial_position_residual, stats.initial_velocity_residual);
  }
}

}  // namespace orthodyn::cli
