#include "report_csv.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "exit_status.h"

namespace orthodyn::cli {

const char* const kReportCsvHeader =
    "scene,integrator,setting,cpu_s,error,position_residual,velocity_residual,energy_drift,steps,"
    "rejected,newton_iterations,factorizations";

std::string ReportCsvRows(const SceneReport& report) {
  std::string out;
  for (const RungResult& r : report.rungs) {
    if (r.failed) continue;
    const IntegratorStats& s = r.stats;
    out += fmt::format("{},{},{},{:.6g},{:.17g},{:.17g},{:.17g},{},{},{},{},{}\n", report.key,
                       r.rung.integrator, r.rung.setting, r.cpu_s, r.error, s.max_position_residual,
                       s.max_velocity_residual,
                       r.energy_drift ? fmt::format("{:.6g}", *r.energy_drift) : std::string(),
                       s.steps, s.rejected_steps, s.newton_iterations, s.numeric_factorizations);
  }
  return out;
}

void WriteReportCsv(const std::filesystem::path& path, const std::vector<SceneReport>& reports) {
  std::ofstream out(path);
  if (!out) {
    throw BadInput(
        fmt::format("{}: cannot open for writing: {}", path.string(), std::strerror(errno)));
  }
  out << kReportCsvHeader << "\n";
  for (const SceneReport& r : reports) out << ReportCsvRows(r);
  out.close();
  if (!out) throw std::runtime_error(fmt::format("{}: write failed", path.string()));
}

}  // namespace orthodyn::cli
