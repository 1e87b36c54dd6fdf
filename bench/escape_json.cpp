#include "cagebench/bench/escape_json.hpp"

#include "cagebench/mesh/tet_mesh.hpp"

#include <nlohmann/json.hpp>

namespace cagebench {

using nlohmann::json;

double deformable_cell_size(const SurfaceMesh& object) {
  return kDeformableCellFactor * default_cell_size(object);
}

json to_json(const TrialResult& t, bool deformable) {
  json j = {{"seed", t.seed},         {"escaped", t.escaped},
            {"unstable", t.unstable}, {"max_distance", t.max_distance},
            {"sim_time", t.sim_time}, {"wall_ms", 1000 * t.wall_time},
            {"steps", t.steps}};
  if (deformable) {
    j["max_strain"] = t.max_strain;
    j["min_wide_part"] = t.min_wide_part;
    j["deformed"] = t.deformed;
    j["kept_feature"] = t.kept_feature;
  }
  return j;
}

json to_json(const EscapeReport& r) {
  json trials = json::array();
  for (const TrialResult& t : r.results) trials.push_back(to_json(t, r.deformable));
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
            {"wall_ms", 1000 * r.wall_time},
            {"trial_ms", r.trials > 0 ? 1000 * r.wall_time / r.trials : 0.0},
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
