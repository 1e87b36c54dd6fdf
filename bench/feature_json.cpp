#include "cagebench/bench/feature_json.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/certificate/loop.hpp"

#include <cmath>

namespace cagebench {

using nlohmann::json;

json to_json(const Vec3& p) {
  return json::array({p.x(), p.y(), p.z()});
}

json to_json(const Polyline& points) {
  json a = json::array();
  for (const Vec3& p : points) a.push_back(to_json(p));
  return a;
}

json to_json(const Neck& neck) {
  json j = {{"path", to_json(neck.path)},
            {"d", neck.d},
            {"epsilon", neck.epsilon},
            {"persistence", neck.persistence}};
  j["ends"] = neck.path.empty()
                  ? json::array()
                  : json::array({to_json(neck.path.front()), to_json(neck.path.back())});
  return j;
}

json to_json(const DoubleFork& fork) {
  json j = {{"p", to_json(fork.p)},
            {"p_prime", to_json(fork.p_prime)},
            {"d", fork.d},
            {"epsilon", fork.epsilon},
            {"central", to_json(fork.central)}};
  if (!fork.p.empty()) {
    j["u"] = to_json(fork.p.front());
    j["v"] = to_json(fork.p.back());
  }
  if (!fork.p_prime.empty()) {
    j["u_prime"] = to_json(fork.p_prime.front());
    j["v_prime"] = to_json(fork.p_prime.back());
  }
  return j;
}

json to_json(const Loop& loop) {
  json tools = json::array();
  json gaps = json::array();
  double longest = 0;
  const double tolerance = gap_tolerance(loop);  // shorter gaps leave the loop closed
  for (std::size_t i = 0; i < loop.tools.size(); ++i) {
    tools.push_back(to_json(loop.tools[i]));
    const Polyline& next = loop.tools[(i + 1) % loop.tools.size()];
    if (loop.tools[i].empty() || next.empty()) continue;
    const double gap = (next.front() - loop.tools[i].back()).norm();
    if (gap > tolerance)
      gaps.push_back(json::array({to_json(loop.tools[i].back()), to_json(next.front())}));
    longest = std::max(longest, gap);
  }
  return {{"tools", tools}, {"gaps", gaps}, {"gap", longest}};
}

Vec3 vec3_from_json(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw InputError(what + ": expected a point [x, y, z]");
  Vec3 p;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) throw InputError(what + ": expected a point [x, y, z] of numbers");
    p[k] = j[k].get<double>();
    if (!std::isfinite(p[k])) throw InputError(what + ": coordinate is not finite");
  }
  return p;
}

Polyline polyline_from_json(const json& j, const std::string& what) {
  if (!j.is_array()) throw InputError(what + ": expected a list of points");
  Polyline points;
  for (std::size_t i = 0; i < j.size(); ++i)
    points.push_back(vec3_from_json(j[i], what + "[" + std::to_string(i) + "]"));
  return points;
}

namespace {

// The entry `index` of report[list_key] when `j` is a report, else `j` itself.
const json& select(const json& j, const char* list_key, const char* own_key, std::string& what,
                   std::size_t index) {
  if (!j.is_object()) throw InputError(what + ": expected a JSON object");
  if (j.contains(own_key)) return j;
  if (!j.contains(list_key) || !j[list_key].is_array())
    throw InputError(what + ": expected '" + own_key + "' or a list '" + list_key + "'");
  const json& list = j[list_key];
  if (index >= list.size())
    throw InputError(what + ": " + list_key + " has " + std::to_string(list.size()) +
                     " entries, no entry " + std::to_string(index));
  what += std::string(": ") + list_key + "[" + std::to_string(index) + "]";
  return list[index];
}

double number(const json& j, const char* key, const std::string& what) {
  if (!j.contains(key) || !j[key].is_number())
    throw InputError(what + "." + key + ": expected a number");
  return j[key].get<double>();
}

}  // namespace

Neck neck_from_json(const json& root, const std::string& file, std::size_t index) {
  std::string what = file;
  const json& j = select(root, "necks", "path", what, index);
  Neck neck;
  neck.path = polyline_from_json(j["path"], what + ".path");
  if (neck.path.size() < 2) throw InputError(what + ".path: needs at least two points");
  neck.d = number(j, "d", what);
  neck.epsilon = number(j, "epsilon", what);
  if (j.contains("persistence") && j["persistence"].is_number())
    neck.persistence = j["persistence"].get<double>();
  return neck;
}

DoubleFork fork_from_json(const json& root, const std::string& file, std::size_t index) {
  std::string what = file;
  const json& j = select(root, "forks", "p", what, index);
  DoubleFork fork;
  fork.p = polyline_from_json(j["p"], what + ".p");
  if (!j.contains("p_prime")) throw InputError(what + ".p_prime: missing");
  fork.p_prime = polyline_from_json(j["p_prime"], what + ".p_prime");
  if (fork.p.size() < 2 || fork.p_prime.size() < 2)
    throw InputError(what + ": p and p_prime need at least two points each");
  fork.d = number(j, "d", what);
  if (j.contains("epsilon") && j["epsilon"].is_number()) fork.epsilon = j["epsilon"].get<double>();
  if (j.contains("central")) fork.central = polyline_from_json(j["central"], what + ".central");
  return fork;
}

Loop loop_from_json(const json& root, const std::string& file, std::size_t index) {
  std::string what = file;
  if (!root.is_object()) throw InputError(what + ": expected a JSON object");
  const json* j = &root;
  if (!root.contains("tools") && !root.contains("points")) {
    if (!root.contains("loops") || !root["loops"].is_array())
      throw InputError(what + ": expected 'tools', 'points' or a list 'loops'");
    if (index >= root["loops"].size())
      throw InputError(what + ": loops has " + std::to_string(root["loops"].size()) +
                       " entries, no entry " + std::to_string(index));
    what += ": loops[" + std::to_string(index) + "]";
    j = &root["loops"][index];
    if (j->contains("loop")) j = &(*j)["loop"];
  }
  Loop loop;
  if (j->contains("tools")) {
    const json& tools = (*j)["tools"];
    if (!tools.is_array() || tools.empty())
      throw InputError(what + ".tools: expected a non-empty list of point lists");
    for (std::size_t i = 0; i < tools.size(); ++i) {
      loop.tools.push_back(
          polyline_from_json(tools[i], what + ".tools[" + std::to_string(i) + "]"));
      if (loop.tools.back().empty())
        throw InputError(what + ".tools[" + std::to_string(i) + "]: empty tool curve");
    }
  } else if (j->contains("points")) {
    Polyline points = polyline_from_json((*j)["points"], what + ".points");
    if (points.size() < 3) throw InputError(what + ".points: a loop needs at least three points");
    if ((points.front() - points.back()).norm() > 0) points.push_back(points.front());
    loop.tools.push_back(std::move(points));
  } else {
    throw InputError(what + ": expected 'tools' or 'points'");
  }
  return loop;
}

json to_json(const Certificate& c) {
  using nlohmann::json;
  json paths = json::array();
  for (const PathLinking& p : c.paths)
    paths.push_back({{"name", to_string(p.path)},
                     {"simple", p.simple},
                     {"inside_object", p.inside_object},
                     {"epsilon", p.epsilon},
                     {"u_outside_S", p.u_outside_S},
                     {"v_outside_S", p.v_outside_S},
                     {"augmentation_method", to_string(p.augmentation_method)},
                     {"augmentation", to_json(p.augmentation)},
                     {"curves_intersect", p.curves_intersect},
                     {"lk", p.lk}});
  json j = {{"feature", to_string(c.feature)},
            {"verdict", to_string(c.verdict)},
            {"theorem", to_string(c.theorem)},
            {"reasons", c.reasons},
            {"paths", paths},
            {"lk", c.paths.empty() ? 0 : c.paths[0].lk},
            {"loop_simple", c.loop_simple},
            {"augmented", c.augmented},
            {"gap", c.gap},
            {"gap_reach", c.gap_reach},
            {"paper_gap", c.paper_gap},
            {"hull_dimension", c.hull_dimension},
            {"diam_S", c.diam_S},
            {"clearance", c.clearance},
            {"penetrates", c.penetrates},
            {"d", c.d},
            {"d_feature", c.d_feature},
            {"d_measured", c.d_measured},
            {"epsilon", c.epsilon},
            {"epsilon_feature", c.epsilon_feature},
            {"epsilon_measured", c.epsilon_measured},
            {"ends_outside_S", c.ends_outside_S}};
  if (c.paths.size() > 1) {
    j["lk_prime"] = c.paths[1].lk;
    j["paths_meet"] = c.paths_meet;
  }
  if (c.reach_checked) {
    j["rho"] = c.rho;
    j["rho_lower"] = c.rho_lower;
    j["rho_farthest"] = to_json(c.rho_farthest);
  }
  return j;
}

json to_json(const GripperModel& model, const SynthesisResult& result) {
  using nlohmann::json;
  auto poses_json = [&](const std::vector<GripperPose>& poses) {
    json a = json::array();
    for (const GripperPose& p : poses) a.push_back(pose_to_json(model, p));
    return a;
  };
  json attempts = json::array();
  for (const Attempt& a : result.attempts)
    attempts.push_back({{"site", a.site},
                        {"trial", a.trial},
                        {"outcome", outcome_name(a.outcome)},
                        {"v1", to_json(Polyline(a.v1))},
                        {"v2", to_json(Polyline(a.v2))},
                        {"penetration", a.penetration},
                        {"poses", poses_json(a.poses)}});
  json j = {{"caged", result.caged}, {"poses", poses_json(result.poses)}, {"attempts", attempts}};
  if (result.caged) j["loop"] = to_json(result.loop);
  return j;
}
}  // namespace cagebench
