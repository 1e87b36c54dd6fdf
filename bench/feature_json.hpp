#pragma once
// JSON forms of the values that commands print and read back: necks, double forks, loops.
// Points are [x, y, z] arrays in metres.

#include "cagebench/base/json_read.hpp"
#include "cagebench/certificate/certificate.hpp"
#include "cagebench/geometry/types.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/synthesis.hpp"

#include <nlohmann/json_fwd.hpp>

#include <string>

namespace cagebench {

nlohmann::json to_json(const Vec3& p);
nlohmann::json to_json(const Polyline& points);

// {"path": [...], "d", "epsilon", "persistence", "ends": [first, last]}
nlohmann::json to_json(const Neck& neck);

// {"p": [...], "p_prime": [...], "d", "epsilon", "central": [...],
//  "u", "v", "u_prime", "v_prime"}
nlohmann::json to_json(const DoubleFork& fork);

// {"tools": [[points], ...], "gaps": [[a, b], ...], "gap": longest gap}: the gaps longer than
// gap_tolerance(loop) (shorter ones leave the loop closed); "gap" is the longest of every gap. A
// plain loop may also be read from {"points": [...]} (closed implicitly).
nlohmann::json to_json(const Loop& loop);

// Readers accept the object itself, or a command's report holding a list ("necks", "forks",
// "loops") from which entry `index` is taken. They throw InputError "FILE: FIELD: problem"
// (base/json_read.hpp), `file` being the file the document was read from, e.g.
// "necks.json: necks[0].path: missing". Lengths are checked against base/number_range.hpp's
// ranges: a neck's d in (0, 1e6], its epsilon and persistence and a fork's d and epsilon in
// [0, 1e6] ("necks.json: necks[0].d: expected a number in (0, 1e6], got -1.0").
Neck neck_from_json(const nlohmann::json& j, const std::string& file, std::size_t index = 0);
DoubleFork fork_from_json(const nlohmann::json& j, const std::string& file, std::size_t index = 0);
Loop loop_from_json(const nlohmann::json& j, const std::string& file, std::size_t index = 0);

// The same readers for a field that is the object itself (a neck, a double fork, a loop with
// "tools" or "points"), e.g. an entry of a scene result; errors name the field's path.
Neck neck_from_json(const JsonField& field);
DoubleFork fork_from_json(const JsonField& field);
Loop loop_from_json(const JsonField& field);

// Every number of the certificate (keys documented in docs/cli.md, section verify).
nlohmann::json to_json(const Certificate& certificate);

// {"caged", "poses": [pose_to_json], "loop" (when caged), "attempts": [{"site", "trial",
// "outcome" (to_string(AttemptOutcome)), "v1": [...], "v2": [...], "penetration", "poses":
// [...]}]}.
nlohmann::json to_json(const GripperModel& model, const SynthesisResult& result);

}  // namespace cagebench
