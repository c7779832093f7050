#include "progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <string>
#include <utility>

namespace orthodyn::cli {
namespace {

constexpr int kWidth = 40;
constexpr auto kRedrawInterval = std::chrono::milliseconds(100);

}  // namespace

ProgressBar::ProgressBar(double total) : ProgressBar(total, isatty(STDERR_FILENO) == 1) {}

ProgressBar::ProgressBar(double total, bool enabled) : total_(total), enabled_(enabled) {}

ProgressBar::ProgressBar(double total, bool enabled, std::string counter)
    : total_(total), enabled_(enabled), counter_(std::move(counter)) {}

ProgressBar::~ProgressBar() { Clear(); }

void ProgressBar::Update(double done) {
  if (!enabled_) return;
  const double fraction = total_ > 0.0 ? std::clamp(done / total_, 0.0, 1.0) : 1.0;
  const int permille = static_cast<int>(fraction * 1000.0);
  // the clock is read only when the bar would change
  if (permille == last_permille_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && permille < 1000 && now - last_draw_ < kRedrawInterval) return;
  last_permille_ = permille;
  last_draw_ = now;
  Draw(done);
}

void ProgressBar::Draw(double done) {
  const double fraction = total_ > 0.0 ? std::clamp(done / total_, 0.0, 1.0) : 1.0;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<size_t>(kWidth), ' ');
  std::fill_n(bar.begin(), filled, '=');
  if (filled < kWidth) bar[static_cast<size_t>(filled)] = '>';
  if (counter_.empty()) {
    std::fprintf(stderr, "\r[%s] %3d%%  t = %.4g / %.4g s", bar.c_str(),
                 static_cast<int>(fraction * 100.0), done, total_);
  } else {
    std::fprintf(stderr, "\r[%s] %3d%%  %s %.4g / %.4g", bar.c_str(),
                 static_cast<int>(fraction * 100.0), counter_.c_str(), done, total_);
  }
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::Clear() {
  if (!drawn_) return;
  std::fputs("\r\033[K", stderr);  // carriage return, erase to the end of the line
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace orthodyn::cli
