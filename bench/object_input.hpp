#pragma once
// The object argument of the feature commands: a mesh file, a point cloud, or a scene file naming
// an object.

#include "cagebench/bench/scene.hpp"
#include "cagebench/geometry/types.hpp"
#include "cagebench/mesh/intake.hpp"

#include <optional>
#include <string>
#include <vector>

namespace cagebench::cli {

// An object ready for analysis: a solid surface.
struct ObjectInput {
  std::string name;     // file stem or scene name
  SurfaceMesh mesh;     // a scene's object in metres (scaled, posed); a file's in its units
  IntakeReport intake;  // how it came in: as is, repaired, reconstructed
  bool self_intersecting = false;  // only with allow_self_intersections
  std::optional<Scene> scene;      // set when the argument was a scene file
};

// What the --repair and --repair-tolerance options ask for.
struct RepairRequest {
  bool repair = false;
  double tolerance = kDefaultRepairTolerance;  // fraction of the bounding-box diagonal
};

// The files MESH or SCENE is read from: the argument itself, and for a scene (*.json) the mesh
// file its object names (none for a recipe). Throws InputError for a malformed scene file. For
// refusing an --out that would overwrite an input (require_safe_output).
std::vector<std::string> object_argument_files(const std::string& mesh_or_scene);

// Loads MESH, a point cloud (reconstructed: mesh/point_cloud.hpp) or SCENE (*.json,
// bench/scene.hpp: the scene's object, scaled and posed, in metres). A mesh is used in its own
// units. With request.repair a mesh that is not solid is repaired (mesh/intake.hpp) and the report
// says how; without it, such a mesh is refused with an InputError naming what is wrong and
// suggesting --repair. With `allow_self_intersections` (and no repair) a surface that is solid but
// for self-intersections is accepted (for analyses that need only a closed manifold, such as the
// curve skeleton) and flagged.
ObjectInput load_object_argument(const std::string& mesh_or_scene, const RepairRequest& request,
                                 bool allow_self_intersections = false);

}  // namespace cagebench::cli
