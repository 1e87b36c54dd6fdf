#pragma once
// The object argument of the feature commands: a mesh file, or a scene file naming an object.

#include "cagebench/bench/scene.hpp"
#include "cagebench/geometry/types.hpp"

#include <optional>

#include <string>
#include <vector>

namespace cagebench::cli {

// An object ready for analysis: a closed surface in metres.
struct ObjectInput {
  std::string name;                  // file stem or scene name
  SurfaceMesh mesh;                  // in metres, after the scene's scale and pose
  std::vector<std::string> repairs;  // what --repair changed (empty when nothing)
  bool self_intersecting = false;    // only with allow_self_intersections
  std::optional<Scene> scene;        // set when the argument was a scene file
};

// Loads MESH or SCENE (*.json, bench/scene.hpp: the scene's object, scaled and posed, in
// metres). A mesh is used in its own units. With `repair`, the mesh is repaired first and the
// changes are listed. Throws InputError when the result is not a solid surface (open,
// non-manifold, self-intersecting, inverted), naming what is wrong. With
// `allow_self_intersections` a surface that is solid but for self-intersections is accepted
// (for analyses that need only a closed manifold, such as the curve skeleton) and flagged.
// The files MESH or SCENE is read from: the argument itself, and for a scene (*.json) the mesh
// file its object names (none for a recipe). Throws InputError for a malformed scene file. For
// refusing an --out that would overwrite an input (require_safe_output).
std::vector<std::string> object_argument_files(const std::string& mesh_or_scene);

ObjectInput load_object_argument(const std::string& mesh_or_scene, bool repair,
                                 bool allow_self_intersections = false);

}  // namespace cagebench::cli
