#pragma once
// Point clouds: reading .xyz/.pts, vertex-only .ply and .pcd files, and reconstructing a closed
// surface from them (CGAL Point Set Processing and Surface Reconstruction behind a plain
// interface).

#include "cagebench/geometry/types.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace cagebench {

struct PointCloud {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;  // empty, or one per point (as given in the file; not normalised)
};

// The fewest points reconstruct_surface accepts.
constexpr std::size_t kMinCloudPoints = 100;

// True when `path` holds a point cloud: a .xyz, .pts or .pcd file, or a .ply file whose header
// declares vertices and no faces (only the header is read). False for other files and for files
// that cannot be opened or are not regular files (read_mesh then reports them).
bool is_point_cloud_file(const std::string& path);

// Reads a point cloud: .xyz/.pts ("x y z" or "x y z nx ny nz" per line, separated by blanks or
// commas; a .pts line may instead carry "x y z intensity [r g b]"; '#' comments and a leading
// count line as written by some scanners are skipped), .ply (ASCII or binary of either byte
// order, vertices with optional nx ny nz of any scalar type, other properties skipped; a file
// with faces is refused), .pcd (DATA ascii or binary, fields x y z and optional
// normal_x/y/z; binary_compressed is refused). Throws InputError with one line naming the file
// and what is wrong (missing, malformed line N, non-finite coordinate, declared counts beyond the
// file's size or max_reader_memory()); bytes of the file appear only as a short excerpt, every
// byte outside printable ASCII written \xNN.
PointCloud read_point_cloud(const std::string& path);

// A surface reconstructed from a cloud and how well it fits the points.
struct SurfaceReconstruction {
  SurfaceMesh mesh;                // closed, manifold, outward, self-intersection-free
  std::string method;              // the reconstruction used, for reports
  bool normals_estimated = false;  // the cloud had no normals
  double mean_distance = 0;        // from the points to the surface
  double max_distance = 0;         // from the points to the surface
  double spacing = 0;              // the cloud's average spacing
};

// Reconstructs a closed surface: a dense cloud averaged per grid cell, a noisy one smoothed,
// normals estimated and oriented where missing, then Poisson reconstruction (alpha wrapped in
// the rare case its surface is not solid). Deterministic: the same cloud gives the same mesh.
// Throws InputError with one line naming `what` and the reason for fewer than kMinCloudPoints
// points, non-finite coordinates, points on one plane or line, and a cloud that does not enclose a
// volume (a single depth view of an object: the surface would have to invent its far side, so
// more than a fifth of its area lies farther than 3 spacings from every point).
SurfaceReconstruction reconstruct_surface(const PointCloud& cloud, const std::string& what);

}  // namespace cagebench
