#pragma once
// The one wall-clock timer of the bench: the algorithms report no timings, their callers time the
// stages with this.

#include "cagebench/base/stage.hpp"

#include <chrono>
#include <cstddef>
#include <map>
#include <mutex>
#include <utility>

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

// The wall-clock milliseconds of the stages an algorithm reports (base/stage.hpp), per stage and
// index; a stage entered again with the same index adds to its time. Thread-safe.
class StageTimes {
 public:
  StageTimes() = default;
  StageTimes(const StageTimes&) = delete;
  StageTimes& operator=(const StageTimes&) = delete;

  // The listener to hand to the algorithm; it records into *this, which must outlive it.
  StageListener listener() {
    return
        [this](Stage stage, StageEvent event, std::size_t index) { record(stage, event, index); };
  }

  // Milliseconds of `stage` summed over its indices; 0 when it was not entered (or not left).
  double ms(Stage stage) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    double sum = 0;
    for (const auto& [key, ms] : total_)
      if (key.first == stage) sum += ms;
    return sum;
  }

  // Milliseconds of `stage` with index `index`; 0 when it was not entered (or not left).
  double ms(Stage stage, std::size_t index) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = total_.find({stage, index});
    return it == total_.end() ? 0.0 : it->second;
  }

 private:
  using Clock = std::chrono::steady_clock;
  using Key = std::pair<Stage, std::size_t>;

  void record(Stage stage, StageEvent event, std::size_t index) {
    const Clock::time_point now = Clock::now();
    const std::lock_guard<std::mutex> lock(mutex_);
    const Key key{stage, index};
    if (event == StageEvent::kBegin) {
      open_[key] = now;
      return;
    }
    const auto it = open_.find(key);
    if (it == open_.end()) return;
    total_[key] += std::chrono::duration<double, std::milli>(now - it->second).count();
    open_.erase(it);
  }

  mutable std::mutex mutex_;
  std::map<Key, Clock::time_point> open_;
  std::map<Key, double> total_;
};

}  // namespace cagebench
