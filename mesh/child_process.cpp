#include "cagebench/mesh/child_process.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <string>

namespace cagebench {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "a vertex is sent as three doubles");

std::optional<SurfaceMesh> compute_in_child_process(
    const std::function<std::optional<SurfaceMesh>()>& compute, int timeout_seconds) {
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
    std::optional<SurfaceMesh> mesh;
    try {
      mesh = compute();
    } catch (...) {
    }
    if (!mesh) ::_exit(3);
    auto send = [&](const void* data, std::size_t bytes) {
      const char* p = static_cast<const char*>(data);
      while (bytes > 0) {
        const ssize_t n = ::write(channel[1], p, bytes);
        if (n <= 0) ::_exit(4);
        p += n;
        bytes -= static_cast<std::size_t>(n);
      }
    };
    const std::uint64_t counts[2] = {mesh->vertices.size(), mesh->faces.size()};
    send(counts, sizeof counts);
    send(mesh->vertices.data(), mesh->vertices.size() * sizeof(Vec3));
    send(mesh->faces.data(), mesh->faces.size() * sizeof(std::array<int, 3>));
    ::_exit(0);
  }
  ::close(channel[1]);
  std::string received;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_seconds);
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
  std::uint64_t counts[2];
  if (received.size() < sizeof counts) return std::nullopt;
  std::memcpy(counts, received.data(), sizeof counts);
  if (received.size() !=
      sizeof counts + counts[0] * sizeof(Vec3) + counts[1] * sizeof(std::array<int, 3>))
    return std::nullopt;
  SurfaceMesh mesh;
  mesh.vertices.resize(counts[0]);
  mesh.faces.resize(counts[1]);
  const char* p = received.data() + sizeof counts;
  std::vector<double> coordinates(3 * counts[0]);
  std::memcpy(coordinates.data(), p, counts[0] * sizeof(Vec3));
  for (std::size_t v = 0; v < counts[0]; ++v)
    mesh.vertices[v] = Vec3(coordinates[3 * v], coordinates[3 * v + 1], coordinates[3 * v + 2]);
  std::memcpy(mesh.faces.data(), p + counts[0] * sizeof(Vec3),
              counts[1] * sizeof(std::array<int, 3>));
  for (const auto& f : mesh.faces)
    for (int v : f)
      if (v < 0 || static_cast<std::uint64_t>(v) >= counts[0]) return std::nullopt;
  return mesh;
}

}  // namespace cagebench
