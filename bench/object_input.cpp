#include "cagebench/bench/object_input.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"

#include <filesystem>

namespace cagebench::cli {

std::vector<std::string> object_argument_files(const std::string& path) {
  std::vector<std::string> files{path};
  if (std::filesystem::path(path).extension() == ".json") {
    const Scene scene = load_scene(path);
    if (!scene.object.mesh_path.empty()) files.push_back(scene.object.mesh_path);
  }
  return files;
}

ObjectInput load_object_argument(const std::string& path, bool repair,
                                 bool allow_self_intersections) {
  ObjectInput input;
  if (std::filesystem::path(path).extension() == ".json") {
    const Scene scene = load_scene(path);
    input.name = scene.name;
    input.mesh = scene_object_mesh(scene);
    input.scene = scene;
  } else {
    input.name = std::filesystem::path(path).stem().string();
    input.mesh = read_mesh(path);
  }
  if (repair) {
    RepairReport changes;
    input.mesh = repair_mesh(input.mesh, RepairOptions{}, &changes);
    input.repairs = changes.changes;
  }
  MeshReport report = analyze_mesh(input.mesh);
  if (allow_self_intersections) {
    input.self_intersecting = report.self_intersecting;
    report.self_intersecting = false;
  }
  require_solid_surface(report, path);
  return input;
}

}  // namespace cagebench::cli
