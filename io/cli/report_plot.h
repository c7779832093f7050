#pragma once

#include <filesystem>
#include <string>

#include "report_run.h"

namespace orthodyn::cli {

/// The gnuplot the report runs: $ORTHODYN_GNUPLOT when set, else `gnuplot` on PATH.
std::string GnuplotProgram();

/// Runs `gnuplot --version`, before any rung is run.
/// @throws BadInput saying that gnuplot is missing (or does not run) and how to install it.
void CheckGnuplot();

/// The gnuplot script of the scene's work-precision plot: error against CPU time, log–log, one
/// curve per integrator (its rungs that did not fail, error > 0), the reference's published CPU
/// figures as labelled points; it writes `png`.
std::string PlotScript(const SceneReport& report, const std::filesystem::path& png);

/// Writes DIR/<key>.gp (PlotScript) and renders DIR/<key>.png with gnuplot in a child process;
/// sets report->png. Nothing is drawn (png stays empty) when no rung has a positive error.
/// @throws std::runtime_error with gnuplot's own message when it fails.
void RenderPlot(const std::filesystem::path& dir, SceneReport* report);

}  // namespace orthodyn::cli
