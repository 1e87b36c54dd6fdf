#pragma once
// The meshes' bytes for the content store (base/content_store.hpp): their content hashed into
// keys, and encoded and decoded bit for bit.

#include "cagebench/base/byte_codec.hpp"
#include "cagebench/base/content_hash.hpp"
#include "cagebench/mesh/tet_mesh.hpp"

#include <vector>

namespace cagebench {

// The points' coordinates, x y z per point.
std::vector<double> point_coordinates(const std::vector<Vec3>& points);
// The points of coordinates x y z per point; throws MalformedBytes when the count is not a
// multiple of 3.
std::vector<Vec3> points_of(const std::vector<double>& coordinates);

// Adds every vertex coordinate and face index of `mesh` to `hash`.
void add_to_hash(ContentHash& hash, const SurfaceMesh& mesh);
// Adds every vertex coordinate, tetrahedron, boundary flag and boundary face of `mesh`.
void add_to_hash(ContentHash& hash, const TetMesh& mesh);

// Writes `mesh`; read_points and read_tet_mesh read back exactly what was written.
void write_points(ByteWriter& out, const std::vector<Vec3>& points);
std::vector<Vec3> read_points(ByteReader& in);
void write_tet_mesh(ByteWriter& out, const TetMesh& mesh);
// Throws MalformedBytes when the bytes are not a tet mesh (an index out of range, a flag count
// that is not the vertex count).
TetMesh read_tet_mesh(ByteReader& in);

}  // namespace cagebench
