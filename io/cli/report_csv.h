#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "report_run.h"

namespace orthodyn::cli {

/// results.csv's header, exactly.
extern const char* const kReportCsvHeader;

/// The rows of the rungs that did not fail, one per rung, every cell a number but `scene`,
/// `integrator` and `setting` (energy_drift empty where energy is not defined): cpu_s %.6g,
/// error and residuals %.17g, energy_drift %.6g, the counts as integers.
std::string ReportCsvRows(const SceneReport& report);

/// Writes `path`: the header, then every scene's rows.
/// @throws BadInput when it cannot be opened; std::runtime_error when a write fails.
void WriteReportCsv(const std::filesystem::path& path, const std::vector<SceneReport>& reports);

}  // namespace orthodyn::cli
