#include "cagebench/bench/plan_json.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/base/json_read.hpp"
#include "cagebench/geometry/json_points.hpp"

#include <nlohmann/json.hpp>

namespace cagebench {
namespace {

nlohmann::json vec_json(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

nlohmann::json motion_json(const Motion& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r)
    rows.push_back({m.linear()(r, 0), m.linear()(r, 1), m.linear()(r, 2)});
  return {{"translation", vec_json(m.translation())}, {"rotation", rows}};
}

nlohmann::json ball_json(const Ball& b) {
  return {{"center", vec_json(b.center)}, {"radius", b.radius}};
}

std::vector<Motion> path_of(const JsonField& run) {
  std::vector<Motion> path;
  for (const JsonField& pose : run.member("path").elements()) {
    Motion m = Motion::Identity();
    m.translation() = read_vec3(pose.member("translation"));
    m.linear() = read_rotation_rows(pose.member("rotation"));
    path.push_back(m);
  }
  if (path.empty()) run.member("path").fail("expected at least one pose");
  return path;
}

}  // namespace

nlohmann::json to_json(const PlanReport& report, bool with_paths) {
  nlohmann::json results = nlohmann::json::array();
  for (const PlanRun& r : report.runs) {
    nlohmann::json j = {{"seed", r.seed},
                        {"outcome", to_string(r.outcome)},
                        {"seconds", r.seconds},
                        {"states_checked", r.states_checked},
                        {"states_per_second", r.seconds > 0 ? r.states_checked / r.seconds : 0.0}};
    if (r.outcome == PlanOutcome::kFailed) j["failure"] = r.failure;
    if (r.outcome == PlanOutcome::kEscaped) {
      j["path_length"] = r.path_length;
      j["path_rotation"] = r.path_rotation;
      j["min_clearance"] = r.min_clearance;
      if (with_paths) {
        nlohmann::json path = nlohmann::json::array();
        for (const Motion& m : r.path) path.push_back(motion_json(m));
        j["path"] = path;
      }
    }
    results.push_back(j);
  }
  return {{"planner", to_string(report.options.planner)},
          {"time_limit", report.options.time_limit},
          {"max_states", report.options.max_states},
          {"runs", report.options.runs},
          {"seed", report.options.seed},
          {"step", report.step},
          {"escapes", report.escapes},
          {"failed", report.failed},
          {"median_escape_s", median_escape_seconds(report)},
          {"object_sphere", ball_json(report.object_sphere)},
          {"tools_sphere", ball_json(report.tools_sphere)},
          {"results", results}};
}

std::string escape_report_key(const nlohmann::json& document, const std::string& file) {
  const JsonField root(document, file);
  if (root.has("results")) return "";
  if (root.has("caged") && root.member("caged").has("results") &&
      root.member("caged").member("escapes").number() > 0)
    return "caged";
  if (root.has("opened")) return "opened";
  if (root.has("caged")) return "caged";
  return "";
}

std::vector<Motion> escape_path_from_json(const nlohmann::json& document, const std::string& file,
                                          int run) {
  const JsonField root(document, file);
  const std::string key = escape_report_key(document, file);
  const JsonField report = key.empty() ? root : root.member(key);
  const JsonField results = report.member("results");
  const std::size_t count = results.require_array();
  if (run >= 0) {
    if (static_cast<std::size_t>(run) >= count)
      results.fail("has " + std::to_string(count) + " runs, no run " + std::to_string(run));
    const JsonField chosen = results.element(run);
    if (!chosen.has("path")) chosen.fail("this run found no escape path");
    return path_of(chosen);
  }
  for (const JsonField& r : results.elements())
    if (r.has("path")) return path_of(r);
  results.fail("no run found an escape path");
  return {};
}

}  // namespace cagebench
