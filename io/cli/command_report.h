#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace orthodyn::cli {

/// `orthodyn report SCENE... [--out DIR] [--rungs N] [--integrators NAMES] [--max-rung-cpu S]`
struct ReportArguments {
  std::vector<std::string> scenes;
  std::string out = "report";
  int rungs = 6;            ///< fixed-step rungs: h ... h/2^(rungs−1)
  std::string integrators;  ///< empty: all (ReportIntegrators()); else names, spaces or commas
  /// A ladder stops after a rung that took longer (CPU s); 20 keeps a report over every benchmark
  /// scene of examples/scenes within 10 minutes (A01 and A02 are the long ones).
  double max_rung_cpu = 20.0;
};

/// Registers the subcommand on `app`; the arguments land in `args`.
CLI::App* AddReportCommand(CLI::App* app, ReportArguments* args);

/// Runs it: checks the arguments and that gnuplot runs, loads every scene (each must have a
/// <reference>), then per scene runs the self reference once (if any) and every ladder, renders
/// the plot, prints one summary line on stdout and rewrites DIR/results.csv and DIR/report.md
/// (so that the scenes done survive a later failure).
/// @return kExitOk, or kExitNumericalFailure when a self reference run fails (stderr names the
///   scene; the scenes before it are written).
/// @throws BadInput, SceneError, ... for bad input (RunReportingErrors maps them).
int RunReport(const ReportArguments& args);

}  // namespace orthodyn::cli
