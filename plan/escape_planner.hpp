#pragma once
// An escape planner independent of the certificate and of the physics: rigid-body motion planning
// for the object in SE(3) among the fixed tools (OMPL), collision by FCL. A run succeeds (the
// object escapes) when it reaches a pose where the object's bounding sphere is clear of the tools'
// bounding sphere. Each run is single-threaded and seeded, in a child process of its own (OMPL
// seeds every generator from one process-wide seed), so a run gives the same path, bit for bit,
// for the same seed, alone or among others.

#include "cagebench/plan/collision.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace cagebench {

enum class PlannerKind {
  kRrtConnect,  // "rrtconnect": OMPL's RRTConnect (bidirectional RRT)
  kBiTrrt,      // "bitrrt": bidirectional transition-based RRT
  kKpiece,      // "kpiece": KPIECE1, on the projection to the object's position
  kPrm,         // "prm": OMPL's LazyPRM (a roadmap grown and checked in one thread)
  kBitStar,     // "bitstar": batch informed trees, stopped at its first solution
};

// The command-line names of the planners, in the order above.
const std::vector<std::string>& planner_names();
std::string to_string(PlannerKind kind);
// Throws InputError naming the accepted names for an unknown name.
PlannerKind planner_kind_from_string(const std::string& name);

struct PlanOptions {
  PlannerKind planner = PlannerKind::kRrtConnect;
  double time_limit = 10;  // seconds of planning per run (> 0)
  // A run also stops after this many collision queries (0: no such bound). A run stopped by it
  // ends alike on every machine; one stopped by the time limit depends on the machine's speed.
  std::uint64_t max_states = 0;
  int runs = 20;           // independent runs, each with its own seed
  std::uint64_t seed = 1;  // run i uses run_seed(seed, i)
  // The longest distance any point of the object moves between two poses checked along a
  // motion; 0 = half the thinnest tool, so that no tool can be passed through between checks.
  double step = 0;
};

enum class PlanOutcome {
  kEscaped,   // a collision-free path to a pose clear of the tools was found
  kNoEscape,  // none was found within the time limit
  kFailed,    // the run did not finish (the planner crashed or overran its time limit)
};
std::string to_string(PlanOutcome outcome);  // "escaped", "no escape", "failed"

struct PlanRun {
  std::uint64_t seed = 0;
  PlanOutcome outcome = PlanOutcome::kFailed;
  double seconds = 0;                // planning time: to the first escape, or the budget spent
  std::uint64_t states_checked = 0;  // collision queries made
  // Escaped only:
  double path_length = 0;    // metres travelled by the object's bounding-sphere centre
  double path_rotation = 0;  // radians turned, summed over the path's segments
  double min_clearance = 0;  // least object-tool distance at the poses and every 4 steps
  std::vector<Motion> path;  // motions of the object from its start placement, start first
  std::string failure;       // kFailed: what went wrong
};

struct PlanReport {
  PlanOptions options;
  double step = 0;     // the motion-check step used (metres)
  Ball object_sphere;  // at the start
  Ball tools_sphere;
  int escapes = 0;
  int failed = 0;
  std::vector<PlanRun> runs;  // in run order
};

// The seed of run `index` of a set of runs with seed `seed`.
std::uint64_t run_seed(std::uint64_t seed, int index);

// Called as each run ends, with the run's index, from the threads running the runs (so it must be
// thread-safe); it must not throw.
using PlanRunListener = std::function<void(int index, const PlanRun& run)>;

// Plans options.runs runs (in parallel, each in its own child process), results in run order,
// each reported to `listener` as it ends. Throws InputError when the
// body starts in collision, for a time limit that is not positive and finite, fewer than one run,
// a negative or non-finite step, and for the errors of CollisionWorld.
PlanReport plan_escapes(const PlanBody& body, const PlanTools& tools, const PlanOptions& options,
                        const PlanRunListener& listener = {});

// One run with seed `seed`, in this process (not reproducible when OMPL has already drawn seeds in
// this process). For tests and benchmarks; plan_escapes isolates each run.
PlanRun plan_escape_run(const CollisionWorld& world, const PlanOptions& options,
                        std::uint64_t seed);

// The median planning time of the escaped runs (0 when none escaped).
double median_escape_seconds(const PlanReport& report);

}  // namespace cagebench
