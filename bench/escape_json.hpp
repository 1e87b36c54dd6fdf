#pragma once
// The JSON form of an escape report, shared by `cagebench escape` and the suite's escape stage
// (keys documented in docs/cli.md, section escape), the trials' wall-clock times it shows, and the
// deformable object's default cell size both use.

#include "cagebench/geometry/types.hpp"
#include "cagebench/sim/escape.hpp"

#include <nlohmann/json_fwd.hpp>

#include <vector>

namespace cagebench {

// The deformable (soft) object's tet mesh has this many times the tet mesher's default cell size
// unless a cell size is given: a soft body's cost grows fast with its node count.
constexpr double kDeformableCellFactor = 2;

// kDeformableCellFactor * default_cell_size(object), in metres.
double deformable_cell_size(const SurfaceMesh& object);

// The soft body of deformable trials is meshed coarser still, kSoftBodyCellFactor times the
// default cell size, unless a cell size is given: the kept feature's rigid core, shaped as the
// feature itself whatever the mesh, carries the guarantee; the shell around it carries the
// strain and the contacts, and its cost grows with its node count.
constexpr double kSoftBodyCellFactor = 4;

// The cell size of the trials' tet mesh: `given` when > 0, else kSoftBodyCellFactor (deformable)
// or kDeformableCellFactor (rigid) times default_cell_size(object), in metres.
double escape_cell_size(const SurfaceMesh& object, bool deformable, double given = 0);

// An escape run and the wall-clock milliseconds of each of its trials (in trial order).
struct TimedEscapeReport {
  EscapeReport report;
  std::vector<double> trial_ms;
  double wall_ms() const;      // summed over the trials
  double sim_to_wall() const;  // simulated over wall-clock time, 0 without wall time
};

// run_escape_trials(setup, options) with each trial timed.
TimedEscapeReport run_timed_escape_trials(const EscapeSetup& setup, const EscapeOptions& options);

// {"trials", "escapes", "unstable", "deformable", "threshold", "object_size", "mass", "force",
//  "torque", "max_distance", "initial_overlap", "escape_seeds", "sim_time" (s, summed),
//  "sim_time_per_trial" (s, over the trials not unstable), "wall_ms" (summed over the trials),
//  "trial_ms" (wall_ms / trials), "results": [{"seed", "escaped", "unstable", "max_distance",
//  "sim_time", "wall_ms", "steps", deformable: "max_strain", "min_wide_part", "deformed",
//  "kept_feature"}], rigid: "rigid_pieces", deformable: "deformed_trials",
//  "escapes_keeping_feature", "max_strain", "initial_wide_part", "min_wide_part", "soft_nodes",
//  "soft_links"}.
nlohmann::json to_json(const TimedEscapeReport& run);

// One trial as in the report's "results" list, `wall_ms` its wall-clock time; `deformable` adds
// the deformable keys.
nlohmann::json to_json(const TrialResult& trial, bool deformable, double wall_ms);

}  // namespace cagebench
