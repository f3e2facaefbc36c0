#pragma once
// Interruption (SIGINT / SIGTERM) and the progress bar of long runs.

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>

namespace gyro::cli {

/// Installs handlers that turn SIGINT/SIGTERM into a flag the run loop polls (called by main).
void install_signal_handlers();
/// True once SIGINT or SIGTERM arrived: stop the run at the next output, keep what was written.
bool interrupted();

/// A progress bar on stderr, drawn only when stderr is a terminal, redrawn at most 5 times a second.
class Progress {
 public:
  Progress(double t0, double t_end) : t0_(t0), t_end_(t_end), enabled_(::isatty(STDERR_FILENO) == 1) {}
  void update(double t) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    draw(t);
  }
  void finish() {
    if (!enabled_) return;
    draw(t_end_);
    std::fputc('\n', stderr);
    enabled_ = false;
  }
  ~Progress() {
    if (enabled_) std::fputc('\n', stderr);
  }

 private:
  void draw(double t) const {
    const double f = t_end_ > t0_ ? (t - t0_) / (t_end_ - t0_) : 1.0;
    const int width = 40, filled = static_cast<int>(f * width + 0.5);
    std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%  t = %.6g", filled, "########################################",
                 width - filled, "", 100 * f, t);
    std::fflush(stderr);
  }
  double t0_, t_end_;
  bool enabled_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace gyro::cli
