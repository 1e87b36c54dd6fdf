#pragma once
// Taking an object in: a mesh file or a point cloud becomes a solid surface (closed, manifold,
// outward, free of self-intersections), repaired or reconstructed when needed, with a record of
// what was done and how far it moved the surface.

#include "cagebench/geometry/types.hpp"
#include "cagebench/mesh/repair.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace cagebench {

// When to repair a mesh (scene key "repair": false | "auto" | true, the --repair flag).
enum class RepairMode {
  kNever,   // a mesh that is not solid is refused
  kAuto,    // repaired only when it is not solid
  kAlways,  // cleaned always (merging duplicate vertices, dropping degenerate faces), then
            // repaired further when not solid
};

// The default largest distance a repair may move the surface, as a fraction of the object's
// bounding-box diagonal (--repair-tolerance).
constexpr double kDefaultRepairTolerance = 0.01;

struct IntakeOptions {
  RepairMode repair = RepairMode::kAuto;
  double repair_tolerance = kDefaultRepairTolerance;  // fraction of the bounding-box diagonal
};

// How an object came in.
enum class IntakeKind {
  kAsIs,           // a solid mesh, used unchanged
  kRepaired,       // a mesh, repaired (the steps say how)
  kReconstructed,  // a point cloud, its surface reconstructed
};

struct IntakeReport {
  IntakeKind kind = IntakeKind::kAsIs;
  std::string format;              // "off", "obj", "xyz", "pcd", ...
  std::vector<std::string> steps;  // one sentence per change, in the order done (empty: as is)
  SurfaceDeviation deviation;      // in the input's units; zero for kAsIs
  std::size_t points = 0;          // point-cloud size (kReconstructed)
};

struct IntakeResult {
  SurfaceMesh mesh;  // a solid surface, in the input's units
  IntakeReport report;
};

// Reads `path` (a mesh: mesh/io.hpp; a point cloud: mesh/point_cloud.hpp) and makes it solid.
// Throws InputError with one line naming the file and the reason when the file cannot be read,
// when the mesh is not solid and options.repair is kNever (the message suggests --repair), or
// when the repair or reconstruction cannot give a solid surface within options.repair_tolerance
// (the message names the distance reached and the option).
IntakeResult intake_file(const std::string& path, const IntakeOptions& options);

// As intake_file for a mesh already in memory; `what` names it in messages.
IntakeResult intake_mesh(const SurfaceMesh& mesh, const IntakeOptions& options,
                         const std::string& what);

// Short words for tables: "as is", "repaired", "reconstructed".
std::string intake_kind_name(IntakeKind kind);

}  // namespace cagebench
