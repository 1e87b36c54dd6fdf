#include "cagebench/bench/escape_json.hpp"

#include "cagebench/bench/timer.hpp"
#include "cagebench/mesh/tet_mesh.hpp"

#include <nlohmann/json.hpp>

namespace cagebench {

using nlohmann::json;

double deformable_cell_size(const SurfaceMesh& object) {
  return kDeformableCellFactor * default_cell_size(object);
}

double escape_cell_size(const SurfaceMesh& object, bool deformable, double given) {
  if (given > 0) return given;
  return deformable ? kSoftBodyCellFactor * default_cell_size(object)
                    : deformable_cell_size(object);
}

double TimedEscapeReport::wall_ms() const {
  double sum = 0;
  for (double ms : trial_ms) sum += ms;
  return sum;
}

double TimedEscapeReport::sim_to_wall() const {
  const double wall = wall_ms();
  return wall > 0 ? 1000 * report.sim_time / wall : 0.0;
}

TimedEscapeReport run_timed_escape_trials(const EscapeSetup& setup, const EscapeOptions& options) {
  StageTimes times;
  TimedEscapeReport run;
  run.report = run_escape_trials(setup, options, times.listener());
  for (std::size_t i = 0; i < run.report.results.size(); ++i)
    run.trial_ms.push_back(times.ms(Stage::kEscapeTrial, i));
  return run;
}

json to_json(const TrialResult& t, bool deformable, double wall_ms) {
  json j = {{"seed", t.seed},         {"escaped", t.escaped},
            {"unstable", t.unstable}, {"max_distance", t.max_distance},
            {"sim_time", t.sim_time}, {"wall_ms", wall_ms},
            {"steps", t.steps}};
  if (deformable) {
    j["max_strain"] = t.max_strain;
    j["min_wide_part"] = t.min_wide_part;
    j["deformed"] = t.deformed;
    j["kept_feature"] = t.kept_feature;
  }
  return j;
}

json to_json(const TimedEscapeReport& run) {
  const EscapeReport& r = run.report;
  json trials = json::array();
  for (std::size_t i = 0; i < r.results.size(); ++i)
    trials.push_back(to_json(r.results[i], r.deformable, run.trial_ms.at(i)));
  const double wall_ms = run.wall_ms();
  const int counted = r.trials - r.unstable;
  json j = {{"trials", r.trials},
            {"escapes", r.escapes},
            {"unstable", r.unstable},
            {"deformable", r.deformable},
            {"threshold", r.threshold},
            {"object_size", r.object_size},
            {"mass", r.mass},
            {"force", r.force},
            {"torque", r.torque},
            {"max_distance", r.max_distance},
            {"initial_overlap", r.initial_overlap},
            {"escape_seeds", r.escape_seeds},
            {"sim_time", r.sim_time},
            {"sim_time_per_trial", counted > 0 ? r.sim_time / counted : 0.0},
            {"wall_ms", wall_ms},
            {"trial_ms", r.trials > 0 ? wall_ms / r.trials : 0.0},
            {"results", trials}};
  if (r.deformable) {
    j["deformed_trials"] = r.deformed_trials;
    j["escapes_keeping_feature"] = r.escapes_keeping_feature;
    j["max_strain"] = r.max_strain;
    j["initial_wide_part"] = r.initial_wide_part;
    j["min_wide_part"] = r.min_wide_part;
    j["soft_nodes"] = r.soft_nodes;
    j["soft_links"] = r.soft_links;
  } else {
    j["rigid_pieces"] = r.rigid_pieces;
  }
  return j;
}

}  // namespace cagebench
