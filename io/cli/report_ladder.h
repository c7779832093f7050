#pragma once

#include <string>
#include <utility>
#include <vector>

#include "orthodyn/io/scene.h"

namespace orthodyn::cli {

/// One setting of a report's ladder: the integrator with a fixed step or a tolerance.
struct Rung {
  std::string integrator;
  std::string setting;  ///< the CSV's `setting`: "h=0.001" or "tol=1e-06"
  SceneIntegrator settings;
};

/// The integrators `orthodyn report` runs on every scene (IntegratorNames()).
std::vector<std::string> ReportIntegrators();

/// The ladder of `integrator` on `scene`: fixed steps h, h/2, ..., h/2^(fixed_rungs−1) from the
/// scene's h for rattle and generalized-alpha (rtol 0, the scene's ρ∞ and h_min); tolerances
/// rtol = atol = 1e-3, 1e-4, ..., 1e-10 for dopri5, the scene's h its first trial step.
std::vector<Rung> ReportLadder(const Scene& scene, const std::string& integrator, int fixed_rungs);

/// The observed order of a ladder: the least-squares slope of log error against log mean step
/// (the duration over the steps taken), −slope against log steps, from its (steps, error) pairs
/// with error > 0. For a fixed-step ladder the mean step is h; for an adaptive one it is what the
/// tolerance bought. NaN with fewer than two usable pairs.
double ObservedOrder(const std::vector<std::pair<double, double>>& steps_error);

}  // namespace orthodyn::cli
