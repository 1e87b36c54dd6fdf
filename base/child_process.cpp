#include "cagebench/base/child_process.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>

namespace cagebench {

std::string ChildResult::why() const {
  switch (end) {
    case ChildEnd::kAnswered:
      return "the child process answered";
    case ChildEnd::kNoAnswer:
      return "the child process exited with code " + std::to_string(code) + " without an answer";
    case ChildEnd::kSignalled: {
      const char* name = ::strsignal(code);
      return "the child process was killed by signal " + std::to_string(code) +
             (name ? std::string(" (") + name + ")" : std::string());
    }
    case ChildEnd::kTimedOut:
      return "the child process ran past its time limit and was killed";
    case ChildEnd::kInProcess:
      return bytes ? "computed in this process" : "the computation in this process gave nothing";
  }
  return "unknown";
}

ChildResult run_in_child_process(const std::function<std::optional<std::string>()>& compute,
                                 double timeout_seconds) {
  const auto in_process = [&] {
    ChildResult result;
    result.end = ChildEnd::kInProcess;
    result.bytes = compute();
    return result;
  };
  int channel[2];
  if (::pipe(channel) != 0) return in_process();
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(channel[0]);
    ::close(channel[1]);
    return in_process();
  }
  if (child == 0) {
    ::close(channel[0]);
    std::optional<std::string> bytes;
    try {
      bytes = compute();
    } catch (...) {
    }
    if (!bytes) ::_exit(3);
    const char* p = bytes->data();
    std::size_t left = bytes->size();
    while (left > 0) {
      const ssize_t n = ::write(channel[1], p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) ::_exit(4);
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    ::_exit(0);
  }
  ::close(channel[1]);
  std::string received;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long long>(timeout_seconds * 1000));
  bool timed_out = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd ready{channel[0], POLLIN, 0};
    if (::poll(&ready, 1, static_cast<int>(std::min<long long>(left, 1000))) < 0 && errno != EINTR)
      break;
    if (!(ready.revents & (POLLIN | POLLHUP))) continue;
    char buffer[1 << 16];
    const ssize_t n = ::read(channel[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    received.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(channel[0]);
  if (timed_out) ::kill(child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  ChildResult result;
  if (timed_out) {
    result.end = ChildEnd::kTimedOut;
  } else if (WIFSIGNALED(status)) {
    result.end = ChildEnd::kSignalled;
    result.code = WTERMSIG(status);
  } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    result.end = ChildEnd::kNoAnswer;
    result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  } else {
    result.end = ChildEnd::kAnswered;
    result.bytes = std::move(received);
  }
  return result;
}

}  // namespace cagebench
