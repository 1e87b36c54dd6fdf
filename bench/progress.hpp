#pragma once
// Progress of long work on stderr: a bar redrawn in place on a terminal, plain lines otherwise.

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace cagebench::cli {

class Progress {
 public:
  // `total` steps; `quiet` prints nothing.
  Progress(std::size_t total, std::string label, bool quiet = false);
  ~Progress();
  // One step finished; `what` names it. Thread-safe.
  void step(const std::string& what);

 private:
  std::size_t total_;
  std::size_t done_ = 0;
  std::string label_;
  bool quiet_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace cagebench::cli
