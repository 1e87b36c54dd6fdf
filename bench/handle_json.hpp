#pragma once
// JSON forms of the handle analysis (`cagebench handles`) and of the interior loop h that
// `cagebench verify --handle` reads. Points are [x, y, z] arrays in metres.

#include "cagebench/features/candidates.hpp"
#include "cagebench/features/handles.hpp"
#include "cagebench/geometry/types.hpp"

#include <nlohmann/json_fwd.hpp>

#include <string>

namespace cagebench {

// "handle loop", "tunnel loop" or "mixed loop".
std::string to_string(SurfaceLoopKind kind);

// {"genus", "components", "min_tunnel_size", "spurious_loops", "handle_loops", "tunnel_loops",
//  "mixed_loops", "surface_loops": [{"kind", "length", "points"}], "handles": [{"interior_loop",
//  "surface_loop", "inside", "clearance", "lk_handle_loop"}]} (docs/cli.md, handles).
nlohmann::json to_json(const HandleAnalysis& analysis);

// A handle as a caging candidate: {"interior_loop", "inside", "clearance", "lk_handle_loop",
// "surface_loop": {"kind", "length", "points"}}; readable by handle_from_json.
nlohmann::json to_json(const HandleFeature& handle);

// The interior loop h of a handle: {"interior_loop": [...]} (closed implicitly), or a report of
// `cagebench handles` from whose list "handles" entry `index` is taken; at least three points.
// Throws InputError "FILE: FIELD: problem" (base/json_read.hpp), e.g.
// "h.json: handles: has 1 entries, no entry 3".
Polyline handle_from_json(const nlohmann::json& j, const std::string& file, std::size_t index = 0);

}  // namespace cagebench
