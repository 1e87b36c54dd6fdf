#include "cagebench/bench/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace cagebench::cli {

Progress::Progress(std::size_t total, std::string label, bool quiet)
    : total_(total),
      label_(std::move(label)),
      quiet_(quiet),
      tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  if (!quiet_ && tty_ && done_ > 0) std::fputc('\n', stderr);
}

void Progress::step(const std::string& what) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (quiet_) return;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (tty_) {
    const int width = 30;
    const int filled = total_ ? static_cast<int>(width * done_ / total_) : width;
    std::fprintf(stderr, "\r%s [%.*s%*s] %zu/%zu %.1fs %-30.30s", label_.c_str(), filled,
                 "##############################", width - filled, "", done_, total_, seconds,
                 what.c_str());
  } else {
    std::fprintf(stderr, "%s: %zu/%zu %s (%.1f s)\n", label_.c_str(), done_, total_, what.c_str(),
                 seconds);
  }
  std::fflush(stderr);
}

}  // namespace cagebench::cli
