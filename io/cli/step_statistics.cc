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
}

}  // namespace orthodyn::cli
