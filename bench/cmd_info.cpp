// `cagebench info MESH`: what a mesh file holds and whether it is a usable solid surface.

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/intake.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/point_cloud.hpp"
#include "cagebench/mesh/repair.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

namespace cagebench::cli::info_command {
namespace {

nlohmann::json box_json(const Box& b) {
  return {{"min", {b.min.x(), b.min.y(), b.min.z()}}, {"max", {b.max.x(), b.max.y(), b.max.z()}}};
}

nlohmann::json report_json(const MeshReport& r) {
  return {{"vertices", r.vertices},
          {"faces", r.faces},
          {"components", r.components},
          {"closed", r.closed},
          {"manifold", r.manifold},
          {"consistently_oriented", r.consistently_oriented},
          {"outward", r.outward},
          {"self_intersecting", r.self_intersecting},
          {"solid", is_solid_surface(r)},
          {"problems", solid_surface_problems(r)},
          {"volume", r.volume},
          {"area", r.area},
          {"bbox", box_json(r.bbox)},
          {"boundary_edges", r.boundary_edges},
          {"non_manifold_edges", r.non_manifold_edges},
          {"non_manifold_vertices", r.non_manifold_vertices},
          {"degenerate_faces", r.degenerate_faces},
          {"duplicate_faces", r.duplicate_faces},
          {"duplicate_vertices", r.duplicate_vertices},
          {"isolated_vertices", r.isolated_vertices}};
}

void print_report(const std::string& title, const MeshReport& r) {
  const Vec3 size = r.bbox.size();
  std::cout << title << '\n'
            << "  vertices " << r.vertices << ", faces " << r.faces << ", components "
            << r.components << '\n'
            << "  closed " << (r.closed ? "yes" : "no") << " (" << r.boundary_edges
            << " boundary edges), manifold " << (r.manifold ? "yes" : "no") << " ("
            << r.non_manifold_edges << " edges, " << r.non_manifold_vertices << " vertices not)\n"
            << "  oriented " << (r.consistently_oriented ? "consistently" : "inconsistently")
            << (r.outward ? ", outward" : "") << ", self-intersecting "
            << (r.self_intersecting ? "yes" : "no") << '\n'
            << "  volume " << r.volume << ", area " << r.area << ", size " << size.x() << " x "
            << size.y() << " x " << size.z() << '\n'
            << "  degenerate faces " << r.degenerate_faces << ", duplicate faces "
            << r.duplicate_faces << ", duplicate vertices " << r.duplicate_vertices
            << ", unused vertices " << r.isolated_vertices << '\n'
            << "  usable as a solid: " << (is_solid_surface(r) ? "yes" : "no");
  std::string problems;
  for (const std::string& p : solid_surface_problems(r))
    problems += (problems.empty() ? "" : ", ") + p;
  if (!problems.empty()) std::cout << " (" << problems << ")";
  std::cout << '\n';
}

struct Options {
  std::string mesh;
  bool json = false;
  bool repair = false;
  bool keep_largest = false;
  double merge_tolerance = 0;
  double tolerance = kDefaultRepairTolerance;
  std::string out;
};

// `info CLOUD`: the cloud's size; with --repair, the reconstructed surface.
int report_cloud(const Options& o) {
  const PointCloud cloud = read_point_cloud(o.mesh);
  nlohmann::json j = {{"file", o.mesh},
                      {"format", "point cloud"},
                      {"points", cloud.points.size()},
                      {"normals", !cloud.normals.empty()}};
  if (o.repair) {
    const IntakeResult surface = intake_file(o.mesh, IntakeOptions{RepairMode::kAuto, o.tolerance});
    if (!o.out.empty()) write_mesh(o.out, surface.mesh);
    const MeshReport after = analyze_mesh(surface.mesh);
    j["repair"] = {{"changes", surface.report.steps},
                   {"hausdorff", surface.report.deviation.hausdorff},
                   {"hausdorff_relative", surface.report.deviation.relative},
                   {"report", report_json(after)}};
    if (!o.out.empty()) j["repair"]["written"] = o.out;
    if (o.json) {
      std::cout << j.dump(2) << '\n';
    } else {
      std::cout << o.mesh << " (point cloud): " << cloud.points.size() << " points\n";
      for (const auto& c : surface.report.steps) std::cout << "  " << c << '\n';
      print_report("reconstructed surface", after);
      if (!o.out.empty()) std::cout << "written to " << o.out << '\n';
    }
    return kExitOk;
  }
  if (o.json)
    std::cout << j.dump(2) << '\n';
  else
    std::cout << o.mesh << " (point cloud): " << cloud.points.size() << " points"
              << (cloud.normals.empty() ? "" : " with normals")
              << "; --repair reconstructs its surface\n";
  return kExitOk;
}

const CommandRegistration registration{Command{
    "info",
    "Report what a mesh file (OBJ, STL, PLY, OFF, glTF/GLB, COLLADA) or point cloud (XYZ, PTS, "
    "PLY, PCD) holds; --repair makes it solid.",
    10, [](CLI::App& app) {
      auto o = std::make_shared<Options>();
      app.add_option("MESH", o->mesh, "Mesh file or point cloud")->required();
      app.add_flag("--json", o->json, "Print JSON (keys documented in docs/cli.md)");
      app.add_flag("--repair", o->repair,
                   "Make the mesh solid: merge duplicate vertices, drop degenerate/duplicate faces "
                   "and unused vertices, orient outward, stitch, fill holes, join overlapping "
                   "shells, wrap what is still self-intersecting; report every change and how far "
                   "the surface moved (for a point cloud: reconstruct its surface)");
      app.add_option("--repair-tolerance", o->tolerance,
                     "With --repair: the farthest the repair may move the surface, as a fraction "
                     "of the bounding-box diagonal (default 0.01)")
          ->check(number_in(kRepairToleranceRange));
      app.add_flag("--keep-largest", o->keep_largest,
                   "With --repair: keep only the largest component");
      app.add_option(
             "--merge-tolerance", o->merge_tolerance,
             "With --repair: merge vertices closer than this (mesh units; default 0 = identical)")
          ->check(number_in(kLengthOrZero));
      app.add_option("--out", o->out,
                     "With --repair: write the repaired mesh here (.off, .obj, .stl)");
      return [o]() {
        require_safe_output("--out", o->out, {o->mesh});
        if (is_point_cloud_file(o->mesh)) return report_cloud(*o);
        MeshReadInfo read_info;
        const SurfaceMesh mesh = read_mesh(o->mesh, &read_info);
        const MeshReport report = analyze_mesh(mesh);
        nlohmann::json j = {{"file", o->mesh}, {"format", read_info.format}};
        j["report"] = report_json(report);
        j["read"] = {{"polygons_split", read_info.polygons_split},
                     {"welded_vertices", read_info.welded_vertices}};
        if (!o->repair) {
          if (o->json)
            std::cout << j.dump(2) << '\n';
          else
            print_report(o->mesh + " (" + read_info.format + ")", report);
          return kExitOk;
        }
        RepairReport preparation;
        const SurfaceMesh prepared =
            o->merge_tolerance > 0 || o->keep_largest
                ? repair_mesh(mesh, RepairOptions{o->merge_tolerance, o->keep_largest},
                              &preparation)
                : mesh;
        SolidRepairOptions options;
        options.clean_always = true;
        options.tolerance = o->tolerance;
        SolidRepair repair = repair_to_solid(prepared, options, o->mesh);
        std::vector<std::string> changes = preparation.changes;
        changes.insert(changes.end(), repair.steps.begin(), repair.steps.end());
        const MeshReport after = analyze_mesh(repair.mesh);
        if (!o->out.empty()) write_mesh(o->out, repair.mesh);
        const RepairReport& cleaning = repair.cleaning;
        j["repair"] = {
            {"changes", changes},
            {"merged_vertices", preparation.merged_vertices + cleaning.merged_vertices},
            {"removed_degenerate_faces",
             preparation.removed_degenerate_faces + cleaning.removed_degenerate_faces},
            {"removed_duplicate_faces",
             preparation.removed_duplicate_faces + cleaning.removed_duplicate_faces},
            {"removed_unused_vertices",
             preparation.removed_isolated_vertices + cleaning.removed_isolated_vertices},
            {"reoriented_faces", preparation.reoriented_faces + cleaning.reoriented_faces},
            {"removed_components", preparation.removed_components},
            {"wrapped", repair.wrapped},
            {"hausdorff", repair.deviation.hausdorff},
            {"hausdorff_relative", repair.deviation.relative},
            {"report", report_json(after)}};
        if (!o->out.empty()) j["repair"]["written"] = o->out;
        if (o->json) {
          std::cout << j.dump(2) << '\n';
        } else {
          print_report(o->mesh + " (" + read_info.format + ")", report);
          std::cout << "repair:\n";
          if (changes.empty()) std::cout << "  nothing to change\n";
          for (const auto& c : changes) std::cout << "  " << c << '\n';
          std::cout << "  moved the surface by at most " << repair.deviation.hausdorff << " ("
                    << 100 * repair.deviation.relative << "% of the diagonal; Hausdorff)\n";
          print_report("after repair", after);
          if (!o->out.empty()) std::cout << "written to " << o->out << '\n';
        }
        return kExitOk;
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::info_command
