#pragma once

#include <string>

#include "orthodyn/solvers/integrator_stats.h"

namespace orthodyn::cli {

/// The summary lines every `simulate` run ends with, whatever it ran (a robot or a scene): Newton
/// iterations per step, factorizations, rejected steps by cause, and the steps with their range.
void AppendStepStatistics(const IntegratorStats& stats, std::string* out);

}  // namespace orthodyn::cli
