#include "cagebench/mesh/child_process.hpp"

#include "cagebench/base/child_process.hpp"

#include <array>
#include <cstdint>
#include <cstring>
#include <string>

namespace cagebench {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "a vertex is sent as three doubles");

std::optional<SurfaceMesh> compute_in_child_process(
    const std::function<std::optional<SurfaceMesh>()>& compute, int timeout_seconds) {
  // The mesh travels as its two counts, then raw coordinates and indices.
  const auto packed = [&]() -> std::optional<std::string> {
    const std::optional<SurfaceMesh> mesh = compute();
    if (!mesh) return std::nullopt;
    const std::uint64_t counts[2] = {mesh->vertices.size(), mesh->faces.size()};
    std::string bytes(reinterpret_cast<const char*>(counts), sizeof counts);
    bytes.append(reinterpret_cast<const char*>(mesh->vertices.data()),
                 mesh->vertices.size() * sizeof(Vec3));
    bytes.append(reinterpret_cast<const char*>(mesh->faces.data()),
                 mesh->faces.size() * sizeof(std::array<int, 3>));
    return bytes;
  };
  const std::optional<std::string> received = run_in_child_process(packed, timeout_seconds).bytes;
  if (!received) return std::nullopt;
  std::uint64_t counts[2];
  if (received->size() < sizeof counts) return std::nullopt;
  std::memcpy(counts, received->data(), sizeof counts);
  if (received->size() !=
      sizeof counts + counts[0] * sizeof(Vec3) + counts[1] * sizeof(std::array<int, 3>))
    return std::nullopt;
  SurfaceMesh mesh;
  mesh.vertices.resize(counts[0]);
  mesh.faces.resize(counts[1]);
  const char* p = received->data() + sizeof counts;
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
