#pragma once
// The intake report (mesh/intake.hpp) in JSON and in one line for people and tables.

#include "cagebench/base/json_read.hpp"
#include "cagebench/mesh/intake.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace cagebench {

// {"kind": "as is" | "repaired" | "reconstructed", "format", "steps": [...], "hausdorff",
// "hausdorff_relative", "points" (reconstructed only)}.
nlohmann::json to_json(const IntakeReport& report);

// The report back from to_json. Throws InputError "FILE: FIELD: problem" for a malformed value.
IntakeReport intake_report_from_json(const JsonField& field);

// One line: "as is", "repaired (joined 3 overlapping shells into one; Hausdorff 0.12 mm, 0.04%)",
// "reconstructed (20000 points; farthest point 2.1 mm, 0.7%)". `metres` says whether the deviation
// is in metres (then printed in mm).
std::string intake_summary(const IntakeReport& report, bool metres);

}  // namespace cagebench
