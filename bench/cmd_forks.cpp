// `cagebench forks MESH|SCENE`: the curve skeleton of an object and its double forks.

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/intake_json.hpp"
#include "cagebench/bench/object_input.hpp"
#include "cagebench/bench/timer.hpp"
#include "cagebench/features/double_fork.hpp"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <iostream>
#include <sstream>

namespace cagebench::cli::forks_command {
namespace {

nlohmann::json skeleton_json(const Skeleton& s, const SkeletonStats& stats) {
  nlohmann::json edges = nlohmann::json::array();
  for (const auto& e : s.edges) edges.push_back({e[0], e[1]});
  return {{"vertex_count", s.vertices.size()},
          {"edge_count", s.edges.size()},
          {"graph_edge_count", stats.graph_edges},
          {"removed_edges", stats.removed_edges},
          {"components", stats.components},
          {"vertices", to_json(Polyline(s.vertices))},
          {"size", s.size},
          {"edges", edges}};
}

nlohmann::json fork_json(const DoubleFork& fork, const SkeletonFork& indices) {
  nlohmann::json j = to_json(fork);
  j["ends"] = {{"u", indices.u},
               {"v", indices.v},
               {"u_prime", indices.u_prime},
               {"v_prime", indices.v_prime}};
  j["central_vertices"] = indices.central;
  return j;
}

std::string point_text(const Vec3& p) {
  std::ostringstream s;
  s << std::setprecision(4) << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

const CommandRegistration registration{Command{
    "forks", "Curve skeleton of an object and its double forks (Definition 12, Algorithm 2).", 30,
    [](CLI::App& app) {
      struct Options {
        std::string object;
        double d = -1;
        std::size_t max_forks = 10;
        double min_edge_length = 0;
        RepairRequest repair;
        bool json = false;
        std::string out;
      };
      auto o = std::make_shared<Options>();
      app.add_option("OBJECT", o->object, "Mesh file, or scene file (.json)")->required();
      app.add_option("--d", o->d,
                     "Report every fork of diameter D (d > D), largest first; without it, the "
                     "fork with the largest d (mesh units; 0: every fork)")
          ->check(number_in(kLengthOrZero));
      app.add_option("--max-forks", o->max_forks, "With --d: report at most this many (default 10)")
          ->transform(integer_in(kCountRange));
      app.add_option("--min-edge-length", o->min_edge_length,
                     "Skeleton resolution: shortest skeleton edge while contracting (mesh units; "
                     "0 = default: 0.002 of the bounding-box diagonal)")
          ->check(number_in(kLengthOrZero));
      add_repair_options(app, o->repair);
      app.add_flag("--json", o->json, "Print JSON (keys documented in docs/cli.md)");
      app.add_option("--out", o->out, "Also write the JSON report to this file");
      return [o]() {
        require_safe_output("--out", o->out, object_argument_files(o->object));
        const ObjectInput input = load_object_argument(o->object, o->repair, true);
        SkeletonOptions skeleton_options;
        skeleton_options.min_edge_length = o->min_edge_length;
        ForkSearchOptions search_options;
        search_options.min_d = o->d;
        search_options.max_forks = o->max_forks;
        StageTimes times;
        const DoubleForkAnalysis a =
            analyze_double_forks(input.mesh, skeleton_options, search_options, times.listener());
        const double skeleton_ms = times.ms(Stage::kSkeleton);
        const double search_ms = times.ms(Stage::kForkSearch);

        nlohmann::json forks = nlohmann::json::array();
        for (std::size_t i = 0; i < a.forks.size(); ++i)
          forks.push_back(fork_json(a.forks[i], a.skeleton_forks[i]));
        nlohmann::json j = {{"object", input.name},
                            {"intake", to_json(input.intake)},
                            {"self_intersecting", input.self_intersecting},
                            {"skeleton", skeleton_json(a.skeleton, a.skeleton_stats)},
                            {"leaves", a.search_stats.leaves},
                            {"forks", forks},
                            {"timing_ms", {{"skeleton", skeleton_ms}, {"search", search_ms}}}};
        if (o->d >= 0) {
          j["min_d"] = o->d;
          j["qualifying"] = a.search_stats.qualifying;
        }
        if (!o->out.empty()) write_file_atomic(o->out, j.dump(2) + "\n");
        if (o->json) {
          std::cout << j.dump(2) << '\n';
          return kExitOk;
        }
        std::cout << input.name << ": skeleton " << a.skeleton.vertices.size() << " vertices, "
                  << a.skeleton.edges.size() << " edges (" << a.skeleton_stats.removed_edges
                  << " cut from cycles), " << a.search_stats.leaves << " leaves\n";
        std::cout.flush();
        print_intake(input);
        if (input.self_intersecting)
          std::cout << "  note: the surface intersects itself; sizes near the crossings are "
                       "approximate\n";
        if (a.forks.empty())
          std::cout << (o->d >= 0 ? "no double fork with d > " + std::to_string(o->d)
                                  : std::string("no double fork"))
                    << '\n';
        if (o->d >= 0 && !a.forks.empty())
          std::cout << a.search_stats.qualifying << " forks with d > " << o->d << ", showing "
                    << a.forks.size() << '\n';
        for (std::size_t i = 0; i < a.forks.size(); ++i) {
          const DoubleFork& f = a.forks[i];
          std::cout << "fork " << i << ": d " << f.d << ", epsilon " << f.epsilon << ", "
                    << f.central.size() << " central vertices\n"
                    << "  p  " << point_text(f.p.front()) << " -> " << point_text(f.p.back())
                    << " (" << f.p.size() << " points)\n"
                    << "  p' " << point_text(f.p_prime.front()) << " -> "
                    << point_text(f.p_prime.back()) << " (" << f.p_prime.size() << " points)\n";
        }
        std::cout << "time: skeleton " << skeleton_ms << " ms, search " << search_ms << " ms\n";
        if (!o->out.empty()) std::cout << "written to " << o->out << '\n';
        return kExitOk;
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::forks_command
