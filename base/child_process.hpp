#pragma once
// Running a computation that may crash, run away or must not share this process's state (an
// experimental library routine, a planner seeded through a global generator) in a forked child
// process with a time limit, its result sent back as bytes.

#include <functional>
#include <optional>
#include <string>

namespace cagebench {

// Runs `compute` in a child process and returns the bytes it returns, or nothing when it returns
// nothing, throws, crashes or runs longer than `timeout_seconds` (it is then killed). When no
// child can be started, `compute` runs in this process. The child must not rely on threads of
// this process (only the calling thread exists in it).
std::optional<std::string> run_in_child_process(
    const std::function<std::optional<std::string>()>& compute, double timeout_seconds);

}  // namespace cagebench
