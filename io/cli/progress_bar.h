#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace orthodyn::cli {

/// A one-line progress bar on stderr, "[=====>    ]  42%  t = 0.42 / 1 s", redrawn in place at
/// most every 0.1 s. It draws only when stderr is a terminal, so that logs and pipes stay clean.
class ProgressBar {
 public:
  /// @param total the simulated time at 100 %.
  explicit ProgressBar(double total);
  /// The same, drawing only when `enabled` (tests; the default asks isatty(stderr)).
  ProgressBar(double total, bool enabled);
  /// Counting `counter` (e.g. "rungs") instead of simulated time: "...  42%  rungs 3 / 7".
  ProgressBar(double total, bool enabled, std::string counter);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  bool enabled() const { return enabled_; }
  /// Reports progress `done` (same unit as total); cheap when nothing needs redrawing.
  void Update(double done);
  /// Erases the bar, so that what follows on stderr starts on a clean line. Idempotent.
  void Clear();

 private:
  void Draw(double done);

  double total_;
  bool enabled_;
  std::string counter_;  ///< empty: simulated time, "t = ... s"
  bool drawn_ = false;
  int last_permille_ = -1;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace orthodyn::cli
