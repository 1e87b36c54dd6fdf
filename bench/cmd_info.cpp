// `cagebench info MESH`: what a mesh file holds and whether it is a usable solid surface.

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"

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
            << "  usable as a solid: " << (is_solid_surface(r) ? "yes" : "no") << '\n';
}

const CommandRegistration registration{Command{
    "info",
    "Report what a mesh file holds (OBJ, STL, PLY, OFF, glTF/GLB, COLLADA); --repair fixes it.", 10,
    [](CLI::App& app) {
      struct Options {
        std::string mesh;
        bool json = false;
        bool repair = false;
        bool keep_largest = false;
        double merge_tolerance = 0;
        std::string out;
      };
      auto o = std::make_shared<Options>();
      app.add_option("MESH", o->mesh, "Mesh file")->required();
      app.add_flag("--json", o->json, "Print JSON (keys documented in docs/cli.md)");
      app.add_flag("--repair", o->repair,
                   "Merge duplicate vertices, drop degenerate/duplicate faces and unused vertices, "
                   "orient outward; report every change");
      app.add_flag("--keep-largest", o->keep_largest,
                   "With --repair: keep only the largest component");
      app.add_option(
             "--merge-tolerance", o->merge_tolerance,
             "With --repair: merge vertices closer than this (mesh units; default 0 = identical)")
          ->check(CLI::NonNegativeNumber);
      app.add_option("--out", o->out,
                     "With --repair: write the repaired mesh here (.off, .obj, .stl)");
      return [o]() {
        require_safe_output("--out", o->out, {o->mesh});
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
        RepairReport changes;
        const SurfaceMesh repaired =
            repair_mesh(mesh, RepairOptions{o->merge_tolerance, o->keep_largest}, &changes);
        const MeshReport after = analyze_mesh(repaired);
        if (!o->out.empty()) write_mesh(o->out, repaired);
        j["repair"] = {{"changes", changes.changes},
                       {"merged_vertices", changes.merged_vertices},
                       {"removed_degenerate_faces", changes.removed_degenerate_faces},
                       {"removed_duplicate_faces", changes.removed_duplicate_faces},
                       {"removed_unused_vertices", changes.removed_isolated_vertices},
                       {"reoriented_faces", changes.reoriented_faces},
                       {"removed_components", changes.removed_components},
                       {"report", report_json(after)}};
        if (!o->out.empty()) j["repair"]["written"] = o->out;
        if (o->json) {
          std::cout << j.dump(2) << '\n';
        } else {
          print_report(o->mesh + " (" + read_info.format + ")", report);
          std::cout << "repair:\n";
          if (changes.changes.empty()) std::cout << "  nothing to change\n";
          for (const auto& c : changes.changes) std::cout << "  " << c << '\n';
          print_report("after repair", after);
          if (!o->out.empty()) std::cout << "written to " << o->out << '\n';
        }
        return kExitOk;
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::info_command
