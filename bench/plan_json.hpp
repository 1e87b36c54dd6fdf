#pragma once
// The JSON form of an escape-planning report, shared by `cagebench plan`, the suite's planner
// stage and `render --escape-path` (keys documented in docs/cli.md, section plan).

#include "cagebench/plan/escape_planner.hpp"

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace cagebench {

// {"planner", "time_limit" (s per run), "max_states" (collision queries per run, 0: no bound),
//  "runs", "seed", "step" (m), "escapes", "failed",
//  "median_escape_s", "object_sphere": {"center", "radius"}, "tools_sphere": {...},
//  "results": [{"seed", "outcome" ("escaped", "no escape", "failed"), "seconds",
//  "states_checked", "states_per_second", escaped: "path_length" (m), "path_rotation" (rad),
//  "min_clearance" (m), "path": [{"translation": [x, y, z], "rotation": [[row] x 3]}], failed:
//  "failure"}]}.
// Without `with_paths` the paths are left out.
nlohmann::json to_json(const PlanReport& report, bool with_paths = true);

// Which report of `document` escape_path_from_json reads: "" for a plan report itself (it has
// "results"), else of a `cagebench plan --json` output "caged" when that report has an escape,
// else "opened" when there is one, else "caged" (or "" when neither is there). Throws InputError
// naming `file` when a report's escape count is malformed.
std::string escape_report_key(const nlohmann::json& document, const std::string& file);

// The path of run `run` (or of the first escaped run when `run` < 0) of a plan report as
// written by to_json, or of a `cagebench plan --json` output (its "caged" report, else its
// "opened" one). Throws InputError naming `file` when there is no such path.
std::vector<Motion> escape_path_from_json(const nlohmann::json& document, const std::string& file,
                                          int run = -1);

}  // namespace cagebench
