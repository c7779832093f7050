#include "report_plot.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "exit_status.h"
#include "report_ladder.h"

extern char** environ;

namespace orthodyn::cli {
namespace {

// A gnuplot single-quoted string: only the quote itself needs escaping, doubled.
std::string Quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

struct ChildResult {
  int spawn_error = 0;  ///< errno of posix_spawnp (ENOENT: not found)
  int status = -1;      ///< the exit status, -1 when it did not exit normally
  std::string output;   ///< stdout and stderr together
};

// The program with its arguments, its output collected in a temporary file (gnuplot writes little).
ChildResult RunChild(const std::vector<std::string>& args, const std::filesystem::path& log) {
  ChildResult result;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  result.spawn_error = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (result.spawn_error == 0) {
    int raw = 0;
    while (waitpid(pid, &raw, 0) < 0 && errno == EINTR) {
    }
    result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }
  std::ifstream in(log);
  std::ostringstream text;
  text << in.rdbuf();
  result.output = text.str();
  std::filesystem::remove(log);
  return result;
}

std::filesystem::path TemporaryLog(const char* what) {
  return std::filesystem::temp_directory_path() /
         fmt::format("orthodyn_report_{}_{}.log", what, getpid());
}

}  // namespace

std::string GnuplotProgram() {
  const char* env = std::getenv("ORTHODYN_GNUPLOT");
  return env != nullptr && *env != '\0' ? env : "gnuplot";
}

void CheckGnuplot() {
  const std::string program = GnuplotProgram();
  const ChildResult r = RunChild({program, "--version"}, TemporaryLog("version"));
  if (r.spawn_error != 0 || r.status != 0) {
    throw BadInput(fmt::format(
        "report: gnuplot is needed to render the plots and '{}' {} (install gnuplot-nox on "
        "Debian, or set ORTHODYN_GNUPLOT to its path)",
        program,
        r.spawn_error != 0
            ? fmt::format("cannot be run: {}", std::strerror(r.spawn_error))
            : fmt::format("--version failed with status {}: {}", r.status, OneLine(r.output))));
  }
}

std::string PlotScript(const SceneReport& report, const std::filesystem::path& png) {
  const SceneReference& ref = report.scene->reference;
  std::string s;
  s += "set terminal pngcairo size 960,640 noenhanced font ',11'\n";
  s += "set output " + Quote(png.string()) + "\n";
  s += "set title " +
       Quote(fmt::format("{}: error against CPU time ({} reference)", report.key,
                         ref.kind == SceneReferenceKind::kExact       ? "exact"
                         : ref.kind == SceneReferenceKind::kPublished ? "published"
                                                                      : "self")) +
       "\n";
  s += "set logscale xy\nset format x '%.0e'\nset format y '%.0e'\n";
  s += "set xlabel 'CPU time (s)'\nset ylabel 'error (the reference''s measure)'\n";
  s += "set grid\nset key outside right top\n";
  std::vector<std::string> plots;
  for (const std::string& integrator : ReportIntegrators()) {
    std::string data;
    for (const RungResult& r : report.rungs) {
      if (r.failed || r.rung.integrator != integrator || !(r.error > 0.0)) continue;
      // a run too short for the clock is drawn at 1 µs rather than dropped from a log axis
      data += fmt::format("{:.6g} {:.6g} {}\n", std::max(r.cpu_s, 1e-6), r.error, r.rung.setting);
    }
    if (data.empty()) continue;
    const std::string block =
        "$" + std::string(integrator == "generalized-alpha" ? "galpha" : integrator);
    s += block + " << EOD\n" + data + "EOD\n";
    // one colour per integrator in every plot, whichever curves a scene has
    const char* colour = integrator == "rattle"              ? "#9400d3"
                         : integrator == "generalized-alpha" ? "#009e73"
                                                             : "#56b4e9";
    plots.push_back(block + " using 1:2 with linespoints lw 2 pt 7 lc rgb '" + colour + "' title " +
                    Quote(integrator));
  }
  if (plots.empty()) return std::string();
  std::string published;
  for (const PublishedCpu& c : ref.cpu) {
    if (!(c.error > 0.0)) continue;
    published += fmt::format("{:.6g} {:.6g} {}\n", c.seconds, c.error, Quote(c.integrator));
  }
  if (!published.empty()) {
    s += "$published << EOD\n" + published + "EOD\n";
    plots.push_back(
        "$published using 1:2 with points pt 5 ps 1.5 lc rgb 'black' title 'published CPU'");
    plots.push_back("$published using 1:2:3 with labels offset char 1,0.7 left notitle");
  }
  s += "plot ";
  for (size_t i = 0; i < plots.size(); ++i) s += (i > 0 ? ", \\\n     " : "") + plots[i];
  s += "\n";
  return s;
}

void RenderPlot(const std::filesystem::path& dir, SceneReport* report) {
  const std::filesystem::path png = std::filesystem::absolute(dir / (report->key + ".png"));
  const std::string script = PlotScript(*report, png);
  report->png.clear();
  if (script.empty()) return;
  const std::filesystem::path gp = dir / (report->key + ".gp");
  {
    std::ofstream out(gp);
    out << script;
    if (!out) throw BadInput(fmt::format("{}: cannot write", gp.string()));
  }
  const ChildResult r = RunChild({GnuplotProgram(), gp.string()}, TemporaryLog("plot"));
  if (r.spawn_error != 0 || r.status != 0 || !std::filesystem::exists(png)) {
    throw std::runtime_error(fmt::format("{}: gnuplot failed (status {}): {}", gp.string(),
                                         r.status, OneLine(r.output)));
  }
  report->png = png.filename().string();
}

}  // namespace orthodyn::cli
