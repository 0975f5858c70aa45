// A progress bar on standard error for long jobs (only when it is a terminal,
// else a line every 10 %).
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace fala::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label)
      : label_(std::move(label)), tty_(::isatty(2) != 0), start_(Clock::now()) {}

  void update(int64_t done, int64_t total) {
    if (total <= 0) return;
    const int percent = static_cast<int>(100 * done / total);
    if (tty_) {
      const auto now = Clock::now();
      if (done != total && now - lastDraw_ < std::chrono::milliseconds(100)) return;
      lastDraw_ = now;
      const int width = 30, filled = width * percent / 100;
      const double elapsed = std::chrono::duration<double>(now - start_).count();
      const double eta =
          done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0;
      std::fprintf(stderr, "\r%s [%s%s] %3d%% %lld/%lld  %.0f s left ", label_.c_str(),
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), percent,
                   static_cast<long long>(done), static_cast<long long>(total), eta);
    } else if (percent / 10 != lastDecile_) {
      lastDecile_ = percent / 10;
      std::fprintf(stderr, "%s: %3d%% (%lld/%lld)\n", label_.c_str(), percent, static_cast<long long>(done),
                   static_cast<long long>(total));
    }
    drawn_ = true;
  }

  void finish() {
    if (tty_ && drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  bool tty_;
  bool drawn_ = false;
  int lastDecile_ = -1;
  Clock::time_point start_, lastDraw_{};
};

}  // namespace fala::cli
