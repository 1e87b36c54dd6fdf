#pragma once
// Running a computation that may crash, run away or must not share this process's state (an
// experimental library routine, a planner seeded through a global generator) in a forked child
// process with a time limit, its result sent back as bytes.

#include <functional>
#include <optional>
#include <string>

namespace cagebench {

// How a child process ended.
enum class ChildEnd {
  kAnswered,   // it sent its bytes and exited
  kNoAnswer,   // `compute` returned nothing or threw (the child exited with a non-zero code)
  kSignalled,  // a signal ended it (a crash)
  kTimedOut,   // it ran past the time limit and was killed
  kInProcess,  // no child could be started: `compute` ran in this process
};

struct ChildResult {
  std::optional<std::string> bytes;  // what `compute` returned, when it answered
  ChildEnd end = ChildEnd::kNoAnswer;
  int code = 0;  // kNoAnswer: the exit code; kSignalled: the signal number
  // One sentence for messages: "the child process was killed by signal 11 (Segmentation fault)".
  std::string why() const;
};

// Runs `compute` in a child process and returns the bytes it returns, or nothing when it returns
// nothing, throws, crashes or runs longer than `timeout_seconds` (it is then killed), with how
// the child ended. When no child can be started, `compute` runs in this process. The child must
// not rely on threads of this process (only the calling thread exists in it).
ChildResult run_in_child_process(const std::function<std::optional<std::string>()>& compute,
                                 double timeout_seconds);

}  // namespace cagebench
