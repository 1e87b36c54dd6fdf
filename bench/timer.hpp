#pragma once
// The one wall-clock timer of the bench: the algorithms report no timings, their callers time the
// stages with this.

#include <chrono>

namespace cagebench {

// Started at construction; elapsed_ms() is the wall-clock time since, in milliseconds.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Writes the milliseconds from its construction to its destruction into `out`.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& out) : out_(out) {}
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;
  ~ScopedTimer() { out_ = watch_.elapsed_ms(); }

 private:
  double& out_;
  Stopwatch watch_;
};

}  // namespace cagebench
