#include "cagebench/bench/object_input.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/point_cloud.hpp"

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

ObjectInput load_object_argument(const std::string& path, const RepairRequest& request,
                                 bool allow_self_intersections) {
  ObjectInput input;
  const IntakeOptions options{request.repair ? RepairMode::kAuto : RepairMode::kNever,
                              request.tolerance};
  if (std::filesystem::path(path).extension() == ".json") {
    Scene scene = load_scene(path);
    // --repair asks for at least "auto"; a scene's own repair setting holds otherwise.
    if (request.repair && scene.object.intake.repair == RepairMode::kNever)
      scene.object.intake.repair = RepairMode::kAuto;
    if (request.repair) scene.object.intake.repair_tolerance = request.tolerance;
    input.name = scene.name;
    input.scene = scene;
    SceneObjectMesh object = scene_object(scene);
    input.mesh = std::move(object.mesh);
    input.intake = std::move(object.intake);
  } else {
    input.name = std::filesystem::path(path).stem().string();
    if (request.repair || is_point_cloud_file(path)) {
      IntakeResult taken = intake_file(path, options);
      input.mesh = std::move(taken.mesh);
      input.intake = std::move(taken.report);
      return input;
    }
    MeshReadInfo info;
    input.mesh = read_mesh(path, &info);
    input.intake.format = info.format;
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
