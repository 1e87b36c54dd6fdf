#include "cagebench/mesh/cache_codec.hpp"

namespace cagebench {
namespace {

template <std::size_t N>
void require_indices(const std::vector<std::array<int, N>>& items, std::size_t vertex_count) {
  for (const auto& item : items)
    for (int v : item)
      if (v < 0 || static_cast<std::size_t>(v) >= vertex_count)
        throw MalformedBytes("index out of range");
}

}  // namespace

std::vector<double> point_coordinates(const std::vector<Vec3>& points) {
  std::vector<double> out;
  out.reserve(3 * points.size());
  for (const Vec3& p : points) out.insert(out.end(), {p.x(), p.y(), p.z()});
  return out;
}

std::vector<Vec3> points_of(const std::vector<double>& coordinates) {
  if (coordinates.size() % 3 != 0) throw MalformedBytes("coordinates not in threes");
  std::vector<Vec3> out(coordinates.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = Vec3(coordinates[3 * i], coordinates[3 * i + 1], coordinates[3 * i + 2]);
  return out;
}

void add_to_hash(ContentHash& hash, const SurfaceMesh& mesh) {
  hash.add_vector(point_coordinates(mesh.vertices));
  hash.add_vector(mesh.faces);
}

void add_to_hash(ContentHash& hash, const TetMesh& mesh) {
  hash.add_vector(point_coordinates(mesh.vertices));
  hash.add_vector(mesh.tets);
  hash.add_vector(mesh.on_boundary);
  hash.add_vector(mesh.boundary_faces);
}

void write_points(ByteWriter& out, const std::vector<Vec3>& points) {
  out.vector(point_coordinates(points));
}

std::vector<Vec3> read_points(ByteReader& in) {
  return points_of(in.vector<double>());
}

void write_tet_mesh(ByteWriter& out, const TetMesh& mesh) {
  write_points(out, mesh.vertices);
  out.vector(mesh.tets);
  out.vector(mesh.on_boundary);
  out.vector(mesh.boundary_faces);
}

TetMesh read_tet_mesh(ByteReader& in) {
  TetMesh mesh;
  mesh.vertices = read_points(in);
  mesh.tets = in.vector<std::array<int, 4>>();
  mesh.on_boundary = in.vector<char>();
  mesh.boundary_faces = in.vector<std::array<int, 3>>();
  require_indices(mesh.tets, mesh.vertices.size());
  require_indices(mesh.boundary_faces, mesh.vertices.size());
  if (!mesh.on_boundary.empty() && mesh.on_boundary.size() != mesh.vertices.size())
    throw MalformedBytes("boundary flags do not match the vertices");
  return mesh;
}

}  // namespace cagebench
