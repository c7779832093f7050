#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "report_run.h"

namespace orthodyn::cli {

/// A scene's section of report.md: the reference (kind, source, how the error is measured), the
/// table of rungs with each ladder's observed order, the plot, the failed rungs and the ladders
/// cut short.
std::string ReportMarkdownSection(const SceneReport& report);

/// Writes report.md: a title, then every scene's section.
/// @throws BadInput when it cannot be opened; std::runtime_error when a write fails.
void WriteReportMarkdown(const std::filesystem::path& path,
                         const std::vector<SceneReport>& reports);

}  // namespace orthodyn::cli
