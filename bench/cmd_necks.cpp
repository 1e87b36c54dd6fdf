// `cagebench necks MESH|SCENE`: the necks of an object (section VI-A, Algorithm 1).

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/intake_json.hpp"
#include "cagebench/bench/object_input.hpp"
#include "cagebench/bench/scene_features.hpp"
#include "cagebench/bench/timer.hpp"
#include "cagebench/features/necks.hpp"
#include "cagebench/mesh/tet_mesh.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace cagebench::cli::necks_command {
namespace {

nlohmann::json report_json(const std::string& name, const ObjectInput& input,
                           const NeckReport& report, const StageTimes& times) {
  nlohmann::json necks = nlohmann::json::array();
  for (std::size_t i = 0; i < report.necks.size(); ++i) {
    const Neck& neck = report.necks[i];
    const NeckDetail& detail = report.details[i];
    nlohmann::json j = to_json(neck);
    j["merge_level"] = detail.merge_level;
    j["merge_point"] = to_json(detail.merge_point);
    j["d_minus_epsilon"] = neck.d - neck.epsilon;
    j["disc_ended"] = detail.disc_ended;
    if (detail.disc_ended) {
      nlohmann::json discs = nlohmann::json::array();
      for (const Disc& disc : detail.end_discs)
        discs.push_back({{"centre", to_json(disc.centre)},
                         {"normal", to_json(disc.normal)},
                         {"radius", disc.radius}});
      j["end_discs"] = discs;
      j["narrow_point"] = to_json(detail.narrow_point);
    }
    necks.push_back(j);
  }
  const double tet_ms = times.ms(Stage::kTetrahedralisation);
  const double distance_ms = times.ms(Stage::kDistanceField);
  const double search_ms = times.ms(Stage::kNeckSearch);
  return {{"object", name},
          {"intake", to_json(input.intake)},
          {"necks", necks},
          {"input_vertices", input.mesh.vertices.size()},
          {"tet_vertices", report.tet_vertices},
          {"tets", report.tets},
          {"surface_vertices", report.surface_vertices},
          {"cell_size", report.cell_size},
          {"max_distance", report.max_distance},
          {"min_d", report.min_d},
          {"persistence_pairs", report.persistence_pairs},
          {"candidates", report.candidates},
          {"disc_candidates", report.disc_candidates},
          {"timing_ms",
           {{"tetrahedralisation", tet_ms},
            {"distance_field", distance_ms},
            {"filtration_and_paths", search_ms},
            {"total", tet_ms + distance_ms + search_ms}}}};
}

void print_point(const Vec3& p) {
  std::printf("(%.4f, %.4f, %.4f)", p.x(), p.y(), p.z());
}

void print_report(const std::string& name, const ObjectInput& input, const NeckReport& report,
                  const StageTimes& times) {
  print_intake(input);
  std::printf("%s: %zu neck%s with d >= %.4g (largest inscribed radius %.4g)\n", name.c_str(),
              report.necks.size(), report.necks.size() == 1 ? "" : "s", report.min_d,
              report.max_distance);
  for (std::size_t i = 0; i < report.necks.size(); ++i) {
    const Neck& n = report.necks[i];
    const NeckDetail& detail = report.details[i];
    std::printf("  neck %zu%s: d %.4g, epsilon %.4g, persistence %.4g, %zu path points\n", i + 1,
                detail.disc_ended ? " (disc-ended)" : "", n.d, n.epsilon, n.persistence,
                n.path.size());
    if (detail.disc_ended)
      std::printf("    flat discs at the ends: R %.4g and %.4g (balls: d %.4g)\n",
                  detail.end_discs[0].radius, detail.end_discs[1].radius, n.d);
    std::printf("    ends ");
    print_point(n.path.front());
    std::printf(" and ");
    print_point(n.path.back());
    std::printf(", narrowest near ");
    print_point(detail.disc_ended ? detail.narrow_point : detail.merge_point);
    std::printf("\n");
  }
  std::printf("tet mesh: %zu vertices (%zu on the surface), %zu tetrahedra, cell size %.4g\n",
              report.tet_vertices, report.surface_vertices, report.tets, report.cell_size);
  std::printf(
      "time: tetrahedralisation %.1f ms, distance field %.1f ms, filtration and paths "
      "%.1f ms\n",
      times.ms(Stage::kTetrahedralisation), times.ms(Stage::kDistanceField),
      times.ms(Stage::kNeckSearch));
}

const CommandRegistration registration{Command{
    "necks", "Find the necks of an object: narrow parts between two wide ones (Definition 14).", 20,
    [](CLI::App& app) {
      struct Options {
        std::string object;
        double d = -1;
        double cell_size = 0;
        double min_persistence = 0.2;
        RepairRequest repair;
        bool json = false, no_disc_ends = false;
        std::string tetgen;
      };
      auto o = std::make_shared<Options>();
      app.add_option("OBJECT", o->object, "Mesh file, or scene file (*.json)")->required();
      app.add_option(
             "--d", o->d,
             "Smallest neck parameter d to report: the wide parts' inscribed radius (object "
             "units; 0: every neck; default: a quarter of the largest inscribed ball's radius)")
          ->check(number_in(kLengthOrZero));
      app.add_option("--cell-size", o->cell_size,
                     "Tetrahedron size (object units; default: bounding box diagonal / 70)")
          ->check(number_in(kPositiveLength));
      app.add_option("--min-persistence", o->min_persistence,
                     "Smallest (birth - merge level) / birth of a reported neck (default 0.2; 0: "
                     "every neck)")
          ->check(number_in(closed_range(0, 1)));
      app.add_flag("--no-disc-ends", o->no_disc_ends,
                   "Only ball-ended necks: skip the necks whose wide parts are thin (flat-disc "
                   "ends; docs/conditions.md)");
      add_repair_options(app, o->repair);
      app.add_option("--tetgen", o->tetgen,
                     "Also write the tetrahedral mesh as STEM.node and STEM.ele (TetGen format)");
      app.add_flag("--json", o->json, "Print JSON (keys documented in docs/cli.md)");
      return [o]() {
        if (!o->tetgen.empty())
          for (const char* extension : {".node", ".ele"})
            require_safe_output("--tetgen", o->tetgen + extension,
                                object_argument_files(o->object));
        const ObjectInput input = load_object_argument(o->object, o->repair);
        // A scene's "features" as the suite reads them; the options given here override them.
        NeckOptions options =
            input.scene ? scene_feature_options(*input.scene).neck : NeckOptions{};
        if (o->d >= 0) options.min_d = o->d;
        if (o->cell_size > 0) {
          options.tet.cell_size = o->cell_size;
          options.tet.cell_size_name = "--cell-size";
        }
        options.min_relative_persistence = o->min_persistence;
        if (o->no_disc_ends) options.disc_ends = false;
        StageTimes times;
        const NeckReport report = find_necks(input.mesh, options, times.listener());
        if (!o->tetgen.empty()) {
          TetOptions tet = options.tet;
          tet.cell_size = report.cell_size;
          write_tetgen(tetrahedralize(input.mesh, tet), o->tetgen);
        }
        if (o->json)
          std::cout << report_json(input.name, input, report, times).dump(2) << '\n';
        else
          print_report(input.name, input, report, times);
        return kExitOk;
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::necks_command
