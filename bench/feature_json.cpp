#include "cagebench/bench/feature_json.hpp"

#include <nlohmann/json.hpp>
#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/base/json_read.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/certificate/loop.hpp"
#include "cagebench/geometry/json_points.hpp"

#include <cmath>
#include <optional>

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

namespace {

// The entry `index` of the report's list `list_key` when `root` has no key `own_key`, else `root`.
JsonField select(const JsonField& root, const std::string& list_key, const std::string& own_key,
                 std::size_t index) {
  root.require_object();
  if (root.has(own_key)) return root;
  if (!root.has(list_key)) root.fail("expected \"" + own_key + "\" or a list \"" + list_key + "\"");
  const JsonField list = root.member(list_key);
  const std::size_t size = list.require_array();
  if (index >= size)
    list.fail("has " + std::to_string(size) + " entries, no entry " + std::to_string(index));
  return list.element(index);
}

}  // namespace

Neck neck_from_json(const json& root, const std::string& file, std::size_t index) {
  return neck_from_json(select(JsonField(root, file), "necks", "path", index));
}

Neck neck_from_json(const JsonField& j) {
  j.require_object();
  Neck neck;
  neck.path = read_polyline(j.member("path"), 2);
  neck.d = j.member("d").number_in(kPositiveLength);
  neck.epsilon = j.member("epsilon").number_in(kLengthOrZero);
  if (const auto persistence = j.optional_member("persistence"))
    neck.persistence = persistence->number_in(kLengthOrZero);
  return neck;
}

DoubleFork fork_from_json(const json& root, const std::string& file, std::size_t index) {
  return fork_from_json(select(JsonField(root, file), "forks", "p", index));
}

DoubleFork fork_from_json(const JsonField& j) {
  j.require_object();
  DoubleFork fork;
  fork.p = read_polyline(j.member("p"), 2);
  fork.p_prime = read_polyline(j.member("p_prime"), 2);
  fork.d = j.member("d").number_in(kLengthOrZero);
  if (const auto epsilon = j.optional_member("epsilon"))
    fork.epsilon = epsilon->number_in(kLengthOrZero);
  if (const auto central = j.optional_member("central")) fork.central = read_polyline(*central);
  return fork;
}

Loop loop_from_json(const json& root, const std::string& file, std::size_t index) {
  const JsonField top(root, file);
  top.require_object();
  std::optional<JsonField> j;
  if (top.has("tools") || top.has("points")) {
    j = top;
  } else {
    if (!top.has("loops")) top.fail("expected \"tools\", \"points\" or a list \"loops\"");
    j = select(top, "loops", "tools", index);
    if (j->has("loop")) j = j->member("loop");
  }
  return loop_from_json(*j);
}

Loop loop_from_json(const JsonField& j) {
  j.require_object();
  Loop loop;
  if (const auto tools = j.optional_member("tools")) {
    for (const JsonField& tool : tools->elements(true))
      loop.tools.push_back(read_polyline(tool, 1));
  } else if (const auto points_field = j.optional_member("points")) {
    Polyline points = read_polyline(*points_field, 3);
    if ((points.front() - points.back()).norm() > 0) points.push_back(points.front());
    loop.tools.push_back(std::move(points));
  } else {
    j.fail("expected \"tools\" or \"points\"");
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
  json j = {{"feature", c.is_handle() ? "handle" : to_string(c.feature)},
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
  if (c.is_handle()) {
    j["lk"] = c.handle.lk;
    j["handle"] = {{"points", c.handle.points},
                   {"inside_object", c.handle.inside_object},
                   {"curves_intersect", c.handle.curves_intersect},
                   {"lk", c.handle.lk},
                   {"epsilon", c.epsilon}};
  }
  if (c.reach_checked) {
    j["rho"] = c.rho;
    j["rho_lower"] = c.rho_lower;
    j["rho_farthest"] = to_json(c.rho_farthest);
  }
  if (c.disc_checked) {
    json ends = json::array();
    for (int e = 0; e < 2; ++e) {
      const Disc& disc = c.end_discs[e];
      ends.push_back({{"end", e == 0 ? "u" : "v"},
                      {"blocked_by", to_string(c.end_block[e])},
                      {"d", c.end_d[e]},
                      {"disc_radius", disc.radius},
                      {"disc_normal", to_json(disc.normal)},
                      {"disc_half_thickness", disc.half_thickness}});
    }
    j["disc"] = {{"needed", c.disc_needed}, {"ends", ends}};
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
                        {"outcome", to_string(a.outcome)},
                        {"v1", to_json(Polyline(a.v1))},
                        {"v2", to_json(Polyline(a.v2))},
                        {"penetration", a.penetration},
                        {"poses", poses_json(a.poses)}});
  json j = {{"caged", result.caged}, {"poses", poses_json(result.poses)}, {"attempts", attempts}};
  if (result.caged) j["loop"] = to_json(result.loop);
  return j;
}
}  // namespace cagebench
