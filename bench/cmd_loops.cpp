// `cagebench loops MESH|SCENE`: a certified caging loop on the surface around each neck and double
// fork of the object (Algorithm 3).

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/intake_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/bench/object_input.hpp"
#include "cagebench/bench/scene_features.hpp"
#include "cagebench/bench/timer.hpp"
#include "cagebench/certificate/caging_loops.hpp"
#include "cagebench/features/analysis.hpp"

#include <tbb/parallel_for.h>
#include <nlohmann/json.hpp>

#include <iostream>

namespace cagebench::cli::loops_command {
namespace {

nlohmann::json loop_entry(const FeatureLoop& f, std::size_t feature_index, double ms) {
  nlohmann::json j = {{"kind", short_name(f.kind)},
                      {"feature_index", feature_index},
                      {"found", f.found},
                      {"length", f.length},
                      {"start", to_json(f.start)},
                      {"start_vertex", f.start_vertex},
                      {"candidates", f.candidates},
                      {"diam_S", f.certificate.diam_S},
                      {"certificate", to_json(f.certificate)},
                      {"timing_ms", ms}};
  if (!f.loop.tools.empty()) {
    j["loop"] = to_json(f.loop);
    j["points"] = to_json(f.loop.tools.front());
  }
  if (!f.found) j["reason"] = f.reason;
  return j;
}

const CommandRegistration registration{Command{
    "loops",
    "A certified caging loop on the surface around each neck and double fork (Algorithm 3).", 40,
    [](CLI::App& app) {
      struct Options {
        std::string object;
        std::string features = "auto";
        double d = -1;
        bool no_shorten = false;
        RepairRequest repair;
        bool json = false;
        std::string out;
      };
      auto o = std::make_shared<Options>();
      app.add_option("OBJECT", o->object, "Mesh file, or scene file (.json)")->required();
      app.add_option("--features", o->features,
                     "necks, forks, both, or auto (necks; double forks when there is no neck, or "
                     "as the scene says)")
          ->check(CLI::IsMember({"auto", "necks", "forks", "both"}));
      app.add_option("--d", o->d,
                     "Smallest neck d (metres; 0: every neck); default: the neck detector's")
          ->check(number_in(kLengthOrZero));
      app.add_flag("--no-shorten", o->no_shorten, "Keep the grown loop as it is");
      add_repair_options(app, o->repair);
      app.add_flag("--json", o->json, "Print JSON (keys documented in docs/cli.md)");
      app.add_option("--out", o->out, "Also write the JSON report to this file");
      return [o]() {
        require_safe_output("--out", o->out, object_argument_files(o->object));
        const ObjectInput input = load_object_argument(o->object, o->repair);
        FeatureOptions fo;
        if (input.scene) {
          const FeatureOptions scene = scene_feature_options(*input.scene);
          if (o->features == "auto") fo = scene;
          fo.neck.min_d = scene.neck.min_d;
          fo.neck.tet = scene.neck.tet;
        }
        if (o->features == "necks") fo.forks = false;
        if (o->features == "forks") fo.necks = false;
        if (o->features == "both") fo.forks_always = true;
        if (o->d >= 0) fo.neck.min_d = o->d;
        StageTimes times;
        const FeatureAnalysis features = detect_features(input.mesh, fo, times.listener());

        const Stopwatch prepare;
        const SurfaceGraph graph(input.mesh);
        const SurfaceQueries surface(input.mesh);
        const double prepare_ms = prepare.elapsed_ms();
        CagingLoopOptions lo;
        lo.shorten = !o->no_shorten;

        // One task per feature, necks first; the loops are grown in parallel and reported in
        // the tasks' order (each loop depends on its feature alone).
        struct Task {
          FeatureKind kind;
          std::size_t index;
        };
        std::vector<Task> tasks;
        if (features.necks)
          for (std::size_t i = 0; i < features.necks->necks.size(); ++i)
            tasks.push_back({FeatureKind::kNeck, i});
        if (features.forks)
          for (std::size_t i = 0; i < features.forks->forks.size(); ++i)
            tasks.push_back({FeatureKind::kDoubleFork, i});
        std::vector<FeatureLoop> results(tasks.size());
        std::vector<double> loop_ms(tasks.size());
        tbb::parallel_for(std::size_t{0}, tasks.size(), [&](std::size_t k) {
          const Stopwatch watch;
          const std::size_t i = tasks[k].index;
          if (tasks[k].kind == FeatureKind::kNeck) {
            // A disc-ended neck's path is nearest the surface in its thin wide parts: its loop
            // grows around the middle of its narrow part.
            CagingLoopOptions neck_options = lo;
            const NeckDetail& detail = features.necks->details[i];
            if (detail.disc_ended) neck_options.start = detail.narrow_point;
            results[k] = neck_caging_loop(graph, surface, features.necks->necks[i], neck_options);
          } else {
            results[k] = fork_caging_loop(graph, surface, features.forks->forks[i], lo);
          }
          loop_ms[k] = watch.elapsed_ms();
        });
        nlohmann::json loops = nlohmann::json::array(), necks = nlohmann::json::array(),
                       forks = nlohmann::json::array();
        if (features.necks)
          for (const Neck& neck : features.necks->necks) necks.push_back(to_json(neck));
        if (features.forks)
          for (const DoubleFork& fork : features.forks->forks) forks.push_back(to_json(fork));
        for (std::size_t k = 0; k < tasks.size(); ++k)
          loops.push_back(loop_entry(results[k], tasks[k].index, loop_ms[k]));
        nlohmann::json j = {{"object", input.name},
                            {"intake", to_json(input.intake)},
                            {"surface_vertices", input.mesh.vertices.size()},
                            {"necks", necks},
                            {"forks", forks},
                            {"loops", loops},
                            {"timing_ms", {{"prepare", prepare_ms}}}};
        if (features.necks) {
          j["tet_vertices"] = features.necks->tet_vertices;
          j["timing_ms"]["necks"] = times.ms(Stage::kDistanceField) + times.ms(Stage::kNeckSearch);
          j["timing_ms"]["tetrahedralisation"] = times.ms(Stage::kTetrahedralisation);
        }
        if (features.forks) {
          j["skeleton_vertices"] = features.forks->skeleton.vertices.size();
          j["timing_ms"]["skeleton"] = times.ms(Stage::kSkeleton);
          j["timing_ms"]["forks"] = times.ms(Stage::kForkSearch);
        }
        if (!o->out.empty()) write_file_atomic(o->out, j.dump(2) + "\n");
        if (o->json) {
          std::cout << j.dump(2) << '\n';
          return kExitOk;
        }
        std::cout << input.name << ": " << necks.size() << " necks, " << forks.size()
                  << " double forks\n";
        if (results.empty()) std::cout << "no feature to cage\n";
        std::size_t neck_i = 0, fork_i = 0;
        for (const FeatureLoop& f : results) {
          const std::size_t index = f.kind == FeatureKind::kNeck ? neck_i++ : fork_i++;
          std::cout << short_name(f.kind) << " " << index << ": ";
          if (f.found)
            std::cout << "loop of " << f.loop.tools.front().size() - 1 << " points, length "
                      << f.length << " m, diam_S " << f.certificate.diam_S << ", "
                      << to_string(f.certificate.verdict) << " ("
                      << to_string(f.certificate.theorem) << ")";
          else
            std::cout << "no verified loop: " << f.reason;
          std::cout << ", " << f.candidates << " candidates\n";
        }
        return kExitOk;
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::loops_command
