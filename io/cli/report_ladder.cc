#include "report_ladder.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace orthodyn::cli {
namespace {

constexpr int kLoosestTolerance = -3;    // 1e-3
constexpr int kTightestTolerance = -10;  // 1e-10

}  // namespace

std::vector<std::string> ReportIntegrators() { return {"rattle", "generalized-alpha", "dopri5"}; }

std::vector<Rung> ReportLadder(const Scene& scene, const std::string& integrator, int fixed_rungs) {
  std::vector<Rung> ladder;
  SceneIntegrator base = scene.integrator;
  base.name = integrator;
  if (integrator == "dopri5") {
    for (int e = kLoosestTolerance; e >= kTightestTolerance; --e) {
      Rung r{integrator, fmt::format("tol={:g}", std::pow(10.0, e)), base};
      r.settings.options.rtol = r.settings.options.atol = std::pow(10.0, e);
      ladder.push_back(r);
    }
    return ladder;
  }
  base.options.rtol = 0.0;
  for (int k = 0; k < fixed_rungs; ++k) {
    Rung r{integrator, "", base};
    r.settings.h = std::ldexp(scene.integrator.h, -k);
    r.setting = fmt::format("h={:g}", r.settings.h);
    ladder.push_back(r);
  }
  return ladder;
}

double ObservedOrder(const std::vector<std::pair<double, double>>& steps_error) {
  double n = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (const auto& [steps, error] : steps_error) {
    if (!(error > 0.0) || !(steps > 0.0)) continue;
    const double x = std::log(steps), y = std::log(error);
    n += 1.0;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double d = n * sxx - sx * sx;
  if (n < 2.0 || !(d > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return -(n * sxy - sx * sy) / d;
}

}  // namespace orthodyn::cli
