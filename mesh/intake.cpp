#include "cagebench/mesh/intake.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/base/number_range.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/point_cloud.hpp"

#include <filesystem>

namespace cagebench {
namespace {

std::string extension_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

std::string intake_kind_name(IntakeKind kind) {
  switch (kind) {
    case IntakeKind::kAsIs:
      return "as is";
    case IntakeKind::kRepaired:
      return "repaired";
    case IntakeKind::kReconstructed:
      return "reconstructed";
  }
  return "as is";
}

IntakeResult intake_mesh(const SurfaceMesh& mesh, const IntakeOptions& options,
                         const std::string& what) {
  validate_mesh(mesh, what);
  if (!(options.repair_tolerance > 0) || !(options.repair_tolerance < 1))
    throw InputError(what +
                     ": the repair tolerance must lie between 0 and 1 (a fraction of the "
                     "diagonal), not " +
                     number_text(options.repair_tolerance, 3));
  IntakeResult result;
  if (options.repair == RepairMode::kNever) {
    const MeshReport report = analyze_mesh(mesh);
    require_solid_surface(report, what);
    result.mesh = mesh;
    return result;
  }
  SolidRepairOptions repair_options;
  repair_options.clean_always = options.repair == RepairMode::kAlways;
  repair_options.tolerance = options.repair_tolerance;
  SolidRepair repair = repair_to_solid(mesh, repair_options, what);
  result.mesh = std::move(repair.mesh);
  result.report.steps = std::move(repair.steps);
  result.report.deviation = repair.deviation;
  result.report.kind = result.report.steps.empty() ? IntakeKind::kAsIs : IntakeKind::kRepaired;
  return result;
}

IntakeResult intake_file(const std::string& path, const IntakeOptions& options) {
  if (is_point_cloud_file(path)) {
    const PointCloud cloud = read_point_cloud(path);
    SurfaceReconstruction surface = reconstruct_surface(cloud, path);
    IntakeResult result;
    result.mesh = std::move(surface.mesh);
    IntakeReport& report = result.report;
    report.kind = IntakeKind::kReconstructed;
    report.format = extension_of(path);
    report.points = cloud.points.size();
    report.steps.push_back(
        std::string(surface.normals_estimated ? "estimated normals, then " : "") +
        "reconstructed the surface from " + std::to_string(report.points) + " points (" +
        surface.method + "; mean distance to the points " + number_text(surface.mean_distance, 3) +
        ", largest " + number_text(surface.max_distance, 3) + ")");
    report.deviation.hausdorff = surface.max_distance;
    const double diagonal = bounding_box(result.mesh).diagonal();
    report.deviation.relative = diagonal > 0 ? surface.max_distance / diagonal : 0;
    return result;
  }
  MeshReadInfo info;
  const SurfaceMesh mesh = read_mesh(path, &info);
  IntakeResult result = intake_mesh(mesh, options, path);
  result.report.format = info.format;
  return result;
}

}  // namespace cagebench
