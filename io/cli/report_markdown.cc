#include "report_markdown.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "exit_status.h"
#include "report_ladder.h"

namespace orthodyn::cli {
namespace {

std::string SelfSetting(const SceneIntegrator& self) {
  return self.options.rtol > 0.0 ? fmt::format("{} rtol={:g} atol={:g}", self.name,
                                               self.options.rtol, self.options.atol)
                                 : fmt::format("{} h={:g}", self.name, self.h);
}

// A table cell must not end the row: '|' escaped.
std::string Cell(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::string ReportMarkdownSection(const SceneReport& report) {
  const Scene& scene = *report.scene;
  const SceneReference& ref = scene.reference;
  std::string s = fmt::format("## {}\n\n", report.key);
  s += fmt::format("- scene file: `{}`\n", report.file);
  s += fmt::format("- reference: {}\n", SceneReferenceKindName(ref.kind));
  s += fmt::format("- source: {}\n", ref.source);
  s += fmt::format("- error measure: {}\n", ref.measure);
  std::string times;
  for (const double t : ref.times) times += (times.empty() ? "" : ", ") + fmt::format("{:g}", t);
  s += fmt::format("- measured at t = {} s\n", times);
  if (ref.kind == SceneReferenceKind::kSelf) {
    s += fmt::format("- self reference run: {}, {:.3g} s CPU (once, reused by every rung)\n",
                     SelfSetting(ref.self), report.self_cpu_s);
  }
  for (const PublishedCpu& c : ref.cpu) {
    s +=
        fmt::format("- published CPU: {} {:g} s at error {:g}\n", c.integrator, c.seconds, c.error);
  }
  s += "\n| integrator | setting | CPU (s) | error | position residual | velocity residual | "
       "energy drift | steps | rejected | Newton iterations | factorizations |\n";
  s += "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const RungResult& r : report.rungs) {
    if (r.failed) continue;
    const IntegratorStats& st = r.stats;
    s += fmt::format("| {} | {} | {:.3g} | {:.3e} | {:.2e} | {:.2e} | {} | {} | {} | {} | {} |\n",
                     r.rung.integrator, r.rung.setting, r.cpu_s, r.error, st.max_position_residual,
                     st.max_velocity_residual,
                     r.energy_drift ? fmt::format("{:.2e}", *r.energy_drift) : std::string("—"),
                     st.steps, st.rejected_steps, st.newton_iterations, st.numeric_factorizations);
  }
  s += "\nObserved order (slope of log error against log mean step, duration / steps):";
  for (const std::string& integrator : ReportIntegrators()) {
    const double order = ReportOrder(report, integrator);
    if (std::isnan(order)) continue;
    s += fmt::format(" {} {:.2f};", integrator, order);
  }
  if (s.back() == ';') {
    s.back() = '\n';
  } else {
    s += '\n';
  }
  s += "\nEnergy drift is max |E − E₀| / max(|E₀|, T₀), T₀ the initial kinetic energy; — where a "
       "force element is not conservative.\n\n";
  if (report.png.empty()) {
    s += "No plot: no rung reached a positive error.\n\n";
  } else {
    s += fmt::format("![{} work-precision plot]({})\n\n", report.key, report.png);
  }
  bool any_failed = false;
  for (const RungResult& r : report.rungs) {
    if (!r.failed) continue;
    if (!any_failed) s += "Failed rungs:\n\n";
    any_failed = true;
    s += fmt::format("- {} {} ({:.3g} s CPU): {}\n", r.rung.integrator, r.rung.setting, r.cpu_s,
                     Cell(OneLine(r.failure)));
  }
  if (any_failed) s += "\n";
  for (const std::string& stop : report.stopped) {
    s += fmt::format("- ladder stopped: {}\n", stop);
  }
  if (!report.stopped.empty()) s += "\n";
  return s;
}

void WriteReportMarkdown(const std::filesystem::path& path,
                         const std::vector<SceneReport>& reports) {
  std::ofstream out(path);
  if (!out) {
    throw BadInput(
        fmt::format("{}: cannot open for writing: {}", path.string(), std::strerror(errno)));
  }
  out << "# Work-precision report\n\n"
         "Each scene's integrators run a ladder of fixed steps (rattle, generalized-alpha: the "
         "scene's h halved at each rung) or of tolerances (dopri5: rtol = atol from 1e-3 to "
         "1e-10); each rung's error is measured as the scene's reference defines it, against the "
         "process CPU time of the run. The numbers are in results.csv.\n\n";
  for (const SceneReport& r : reports) out << ReportMarkdownSection(r);
  out.close();
  if (!out) throw std::runtime_error(fmt::format("{}: write failed", path.string()));
}

}  // namespace orthodyn::cli
