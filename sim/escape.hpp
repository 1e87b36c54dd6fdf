#pragma once
// Escape trials: the caging tools held fixed, the object made dynamic (a rigid compound of convex
// pieces, or a soft body made from its tetrahedral mesh), pushed by random forces and torques
// under gravity in a random direction. A trial is an escape when the object's distance from the
// caging loop exceeds a threshold. Every trial is replayable from its own seed and bit-for-bit
// deterministic: one Bullet world per trial, stepped single-threaded in a fixed order.

#include "cagebench/base/stage.hpp"
#include "cagebench/certificate/kept_feature.hpp"
#include "cagebench/geometry/oriented_box.hpp"
#include "cagebench/geometry/types.hpp"
#include "cagebench/mesh/tet_mesh.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cagebench {

struct EscapeSetup {
  SurfaceMesh object;                  // the object's surface (escape distance, size)
  TetMesh tets;                        // the object's solid: soft body and convex pieces
  std::vector<OrientedBox> obstacles;  // the caging tools, static
  Loop loop;                           // the caging loop the escape distance is measured from
  std::vector<KeptFeature> features;   // what a deformable object keeps
};

struct EscapeOptions {
  int trials = 16;
  std::uint64_t seed = 1;
  double sim_time = 2.0;       // simulated seconds per trial (a trial stops early on escape)
  double dt = 1.0 / 480.0;     // fixed time step; at most 1/480 s
  int solver_iterations = 30;  // constraint solver iterations of the rigid bodies
  // Position iterations of the soft body per step. Link stiffness values are given per iteration
  // at kStiffnessReferenceIterations and converted so that a link closes the same fraction of its
  // stretch per step: k_n = 1 - (1 - k)^(30 / n).
  int soft_iterations = 10;
  double escape_threshold = 0;  // metres; 0 = twice the object's size (bounding-box diagonal)
  double density = 500;         // kg/m^3
  double gravity = 9.81;        // m/s^2, in a random direction per trial
  // Random pushes: piecewise-constant forces and torques, each segment lasting
  // [segment_min, segment_max] s with magnitude uniform in [0, force] (N) and [0, torque] (N m).
  // 0 = automatic: force = 3 m g; torque = least principal moment * force / (m * size / 2).
  double force = 0;
  double torque = 0;
  double segment_min = 0.05;
  double segment_max = 0.25;
  double friction = 0.5;
  // Rigid pieces: tets are clustered by centroid into cubic cells of this edge (0 = the object's
  // size / 10); each cluster becomes the convex hull of its vertices.
  double piece_size = 0;
  // Deformable object (soft body from the tet mesh, links along tet edges).
  bool deformable = false;
  // The kept features become one rigid core body shaped as them (capsules of radius thickness
  // along each path, balls of radius end_radius at a neck's ends), carrying the mass of the
  // soft body's nodes inside it, which are anchored to it. Nodes are anchored out to the
  // thickness, or farther (by factors of 1.25) where a mesh coarser than the tube has no node
  // that close to the path, so the core holds the soft body all along the path. Links between
  // anchored nodes get feature_stiffness.
  // Thin walls (one tet across) have no bending stiffness from the tet edges alone: every pair of
  // boundary triangles sharing an edge also gets a link of ordinary material between their far
  // corners (a bending link, as in cloth), so that a shell folds like a soft wall, not like a
  // hinged sheet whose through-wall edges stretch by multiples of their length.
  bool bending_links = true;
  double stiffness = 0.05;         // link stiffness (0..1] of ordinary material
  double feature_stiffness = 1.0;  // link stiffness between nodes inside a kept feature
  bool keep_wide_parts = true;     // false: the wide parts are ordinary material (a control)
  // Random squeezes (deformable only): zero-mean body loads stretching or compressing the object
  // along a random axis, peak acceleration squeeze * g at the object's extent.
  double squeeze = 2.0;
  double min_strain = 0.10;  // a deformable trial counts only when it reaches this strain
  // A wide part counts as kept while its size (distance from its centre to the surface) stays
  // >= (1 - tol) * end_radius. The soft shell does not collide with its own rigid core, so a
  // crushed shell can pass into the core and lower this proxy although the core is intact.
  double feature_tolerance = 0.20;
  int check_every = 4;  // steps between measurements
};

// The number of soft-body position iterations the stiffness options are stated for.
constexpr int kStiffnessReferenceIterations = 30;

// The per-iteration link stiffness for `iterations` position iterations that closes the same
// fraction of a link's stretch per step as `stiffness` does at kStiffnessReferenceIterations:
// 1 - (1 - stiffness)^(30 / iterations); 1 stays 1. `stiffness` in (0, 1], iterations >= 1.
double stiffness_for_iterations(double stiffness, int iterations);

struct TrialResult {
  std::uint64_t seed = 0;   // replay with run_escape_trial(setup, options, seed)
  bool escaped = false;     // distance from the loop exceeded the threshold
  bool unstable = false;    // the simulation produced non-finite positions (trial discarded)
  double max_distance = 0;  // largest distance of the object from the loop
  double sim_time = 0;      // simulated seconds
  std::uint64_t steps = 0;
  // Deformable only:
  double max_strain = 0;               // largest relative change of a tet edge length
  double min_wide_part = 0;            // smallest distance of a wide part's centre to the surface
  bool deformed = false;               // max_strain >= min_strain: counts as a deformable trial
  bool kept_feature = true;            // the wide parts kept their size (in the deformation class)
  Vec3 final_position = Vec3::Zero();  // object's centre of mass at the end
};

struct EscapeReport {
  int trials = 0;
  int escapes = 0;
  int unstable = 0;
  bool deformable = false;
  int deformed_trials = 0;             // deformable: trials that reached min_strain
  int escapes_keeping_feature = 0;     // deformable: escapes whose deformation kept the feature
  double threshold = 0;                // metres
  double object_size = 0;              // bounding-box diagonal
  double mass = 0;                     // kg
  double force = 0, torque = 0;        // magnitudes used
  int rigid_pieces = 0;                // convex pieces of the rigid body
  int soft_nodes = 0, soft_links = 0;  // soft body size (links: tet edges and bending links)
  double initial_wide_part = 0;        // deformable: smallest wide-part size at rest
  double min_wide_part = 0;            // deformable: smallest wide-part size in any trial
  int initial_overlap = 0;  // surface vertices inside a tool at the start (tools penetrate)
  double max_distance = 0;  // over all trials
  double max_strain = 0;    // over all trials
  double sim_time = 0;      // simulated seconds, summed over the trials
  std::vector<TrialResult> results;  // in trial order
  std::vector<std::uint64_t> escape_seeds;
};

// The seed of trial `index` of a run with global seed `seed` (a SplitMix64 mix of both).
std::uint64_t trial_seed(std::uint64_t seed, int index);

// Runs options.trials trials in parallel (TBB; one Bullet world per trial), results in trial
// order; identical inputs give identical reports. Reports each trial as the stage kEscapeTrial
// with the trial's index to `listener` (from the threads running them). Throws InputError for an
// empty object or tet mesh, a non-positive density, dt > 1/480 s, or a bad option.
EscapeReport run_escape_trials(const EscapeSetup& setup, const EscapeOptions& options,
                               const StageListener& listener = {});

// Runs the single trial whose seed is `seed` (as reported in TrialResult::seed).
TrialResult run_escape_trial(const EscapeSetup& setup, const EscapeOptions& options,
                             std::uint64_t seed);

// The largest relative edge-length change between two placements of the same tet mesh.
double max_edge_strain(const TetMesh& rest, const std::vector<Vec3>& deformed);

// The distance from point `p` to the closed loop (tools and gap segments).
double distance_to_loop(const Vec3& p, const Loop& loop);

}  // namespace cagebench
