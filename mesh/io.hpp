#pragma once
// Reading and writing surface meshes.

#include "cagebench/geometry/types.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace cagebench {

// The largest mesh read_mesh accepts; larger files are refused with an InputError.
constexpr std::size_t kMaxMeshFaces = 20'000'000;

// The memory a reader may commit to a file's declared counts, in bytes: the environment variable
// CAGEBENCH_MAX_MEMORY when set (a positive integer), otherwise kDefaultMaxReaderMemory. Throws
// InputError when the variable is set to anything else.
constexpr std::uint64_t kDefaultMaxReaderMemory = 4ull << 30;  // 4 GiB
std::uint64_t max_reader_memory();

// What read_mesh saw besides the mesh itself.
struct MeshReadInfo {
  std::string format;               // "off", "obj", "stl", "ply", "gltf", "dae", ...
  std::size_t polygons_split = 0;   // faces with more than three corners, fanned into triangles
  std::size_t welded_vertices = 0;  // corners merged (identical positions; not for OFF)
};

// Reads OBJ, STL (ASCII and binary), PLY, OFF, glTF/GLB or COLLADA into one triangle mesh (all
// meshes of a scene file, node transforms applied). Throws InputError with one line naming the
// file and what is wrong: missing, unknown format, unreadable, empty, NaN/Inf coordinates,
// face indices out of range, or more than kMaxMeshFaces faces. Before anything is allocated, the
// counts and lengths an OFF, PLY or GLB file declares are checked against the bytes the file holds
// and against max_reader_memory(), so that a tiny file cannot claim gigabytes.
SurfaceMesh read_mesh(const std::string& path, MeshReadInfo* info = nullptr);

// Writes the mesh as OFF, OBJ or STL (binary), chosen by the file's extension. The file appears
// complete or not at all (written to a temporary file, then renamed). Throws InputError for an
// unknown extension or an unwritable folder.
void write_mesh(const std::string& path, const SurfaceMesh& mesh);

// The largest coordinate magnitude accepted in a mesh or point cloud: beyond it, areas and
// volumes (products of three coordinates) would overflow a double.
inline constexpr double kMaxCoordinate = 1e100;

// Throws InputError naming the point unless every coordinate of `p` is finite and at most
// kMaxCoordinate in magnitude; `what` names the input and `point` the point ("vertex 3").
void check_coordinates(const Vec3& p, const std::string& what, const std::string& point);

// Throws InputError unless every coordinate passes check_coordinates and every face index names a
// vertex.
void validate_mesh(const SurfaceMesh& mesh, const std::string& what);

}  // namespace cagebench
