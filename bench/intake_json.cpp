#include "cagebench/bench/intake_json.hpp"

#include "cagebench/base/number_range.hpp"
#include "cagebench/bench/names.hpp"

#include <algorithm>

namespace cagebench {

nlohmann::json to_json(const IntakeReport& report) {
  nlohmann::json j = {{"kind", intake_kind_name(report.kind)},
                      {"format", report.format},
                      {"steps", report.steps},
                      {"hausdorff", report.deviation.hausdorff},
                      {"hausdorff_relative", report.deviation.relative}};
  if (report.kind == IntakeKind::kReconstructed) j["points"] = report.points;
  return j;
}

IntakeReport intake_report_from_json(const JsonField& field) {
  field.require_object({"kind", "format", "steps", "hausdorff", "hausdorff_relative", "points"});
  IntakeReport report;
  const std::string kind = field.member("kind").one_of({"as is", "repaired", "reconstructed"});
  for (IntakeKind k : {IntakeKind::kAsIs, IntakeKind::kRepaired, IntakeKind::kReconstructed})
    if (intake_kind_name(k) == kind) report.kind = k;
  report.format = field.member("format").string();
  for (const JsonField& step : field.member("steps").elements())
    report.steps.push_back(step.string());
  report.deviation.hausdorff = field.member("hausdorff").number();
  report.deviation.relative = field.member("hausdorff_relative").number();
  if (field.has("points"))
    report.points =
        static_cast<std::size_t>(field.member("points").integer_in(kNonNegativeInteger));
  return report;
}

std::string intake_summary(const IntakeReport& report, bool metres) {
  if (report.kind == IntakeKind::kAsIs) return "as is";
  const double scale = metres ? 1000 : 1;
  const std::string distance = number_text(scale * report.deviation.hausdorff, 3) +
                               (metres ? " mm" : "") + ", " +
                               percent_text(report.deviation.relative, 2);
  if (report.kind == IntakeKind::kReconstructed)
    return "reconstructed (" + std::to_string(report.points) + " points; farthest point " +
           distance + ")";
  // Rounding only: the surface kept its place.
  const std::string deviation =
      report.deviation.relative < 1e-9 ? "Hausdorff 0" : "Hausdorff " + distance;
  // Each step by its first words (up to its first parenthesis).
  std::string steps;
  for (const std::string& step : report.steps)
    steps += step.substr(0, std::min(step.find(" ("), step.size())) + "; ";
  return "repaired (" + steps + deviation + ")";
}

}  // namespace cagebench
