#include "cagebench/bench/handle_json.hpp"

#include "cagebench/base/json_read.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/geometry/json_points.hpp"

#include <nlohmann/json.hpp>

namespace cagebench {

using nlohmann::json;

std::string to_string(SurfaceLoopKind kind) {
  switch (kind) {
    case SurfaceLoopKind::kHandle:
      return "handle loop";
    case SurfaceLoopKind::kTunnel:
      return "tunnel loop";
    case SurfaceLoopKind::kMixed:
      return "mixed loop";
  }
  return "";
}

json to_json(const HandleFeature& handle) {
  const SurfaceHomologyLoop& l = handle.surface;
  return {{"interior_loop", to_json(handle.interior.points)},
          {"inside", handle.interior.inside},
          {"clearance", handle.interior.clearance},
          {"lk_handle_loop", handle.interior.lk_handle_loop},
          {"surface_loop",
           {{"kind", to_string(l.kind)}, {"length", l.length}, {"points", to_json(l.points)}}}};
}

json to_json(const HandleAnalysis& a) {
  json loops = json::array(), handles = json::array();
  for (const SurfaceHomologyLoop& l : a.loops)
    loops.push_back(
        {{"kind", to_string(l.kind)}, {"length", l.length}, {"points", to_json(l.points)}});
  for (const InteriorLoop& h : a.interior)
    handles.push_back({{"interior_loop", to_json(h.points)},
                       {"surface_loop", h.surface_loop},
                       {"inside", h.inside},
                       {"clearance", h.clearance},
                       {"lk_handle_loop", h.lk_handle_loop}});
  return {{"genus", a.genus},
          {"components", a.components},
          {"min_tunnel_size", a.min_tunnel_size},
          {"spurious_loops", a.spurious_loops},
          {"handle_loops", a.count(SurfaceLoopKind::kHandle)},
          {"tunnel_loops", a.count(SurfaceLoopKind::kTunnel)},
          {"mixed_loops", a.count(SurfaceLoopKind::kMixed)},
          {"surface_loops", loops},
          {"handles", handles}};
}

Polyline handle_from_json(const json& root, const std::string& file, std::size_t index) {
  const JsonField top(root, file);
  top.require_object();
  if (top.has("interior_loop")) return read_polyline(top.member("interior_loop"), 3);
  if (!top.has("handles")) top.fail("expected \"interior_loop\" or a list \"handles\"");
  const JsonField list = top.member("handles");
  const std::size_t size = list.require_array();
  if (index >= size)
    list.fail("has " + std::to_string(size) + " entries, no entry " + std::to_string(index));
  const JsonField entry = list.element(index);
  entry.require_object();
  return read_polyline(entry.member("interior_loop"), 3);
}

}  // namespace cagebench
