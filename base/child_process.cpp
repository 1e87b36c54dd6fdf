#include "cagebench/base/child_process.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>

namespace cagebench {

std::optional<std::string> run_in_child_process(
    const std::function<std::optional<std::string>()>& compute, double timeout_seconds) {
  int channel[2];
  if (::pipe(channel) != 0) return compute();
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(channel[0]);
    ::close(channel[1]);
    return compute();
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
  if (timed_out || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return std::nullopt;
  return received;
}

}  // namespace cagebench
