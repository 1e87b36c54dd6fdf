#pragma once
// Caging configurations for one or two grippers, found by simulated approach-and-close motions:
// the loop-based (Algorithm 4) and region-based (Algorithms 5 and 6) methods of the paper. Each
// attempt approaches along V1 until the first contact, closes the fingers until the first
// contact, reads the caging loop off the gripper(s) and hands it to a verifier; the first
// verified configuration is returned. With two hands the second hand moves in a world that also
// holds the first hand's final boxes, so the hands may touch but never overlap. Deterministic for a
// given seed.

#include "cagebench/geometry/types.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/sim/world.hpp"

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace cagebench {

// Decides whether a loop cages the object (a certificate check); true means caged.
using LoopVerifier = std::function<bool(const Loop&)>;

struct SynthesisOptions {
  std::uint64_t seed = 1;
  int tries_per_edge = 50;        // Algorithm 6
  int hands = 1;                  // 1 or 2
  double standoff = 0.01;         // start distance of the foremost gripper point from the target
  double max_approach = 0.5;      // longest approach motion (metres)
  double resolution = 1e-4;       // motion resolution (metres), see move_until_collision
  double max_penetration = 1e-3;  // a final configuration penetrating deeper is refused
  double min_hand_angle = 0.75 * 3.14159265358979323846;  // two hands: angle between V1s
  bool paper_gap = false;  // certify gaps by the paper's epsilon' < epsilon (CertificateOptions)
  // Asked before each attempt; true ends the search there (a time budget, an interruption). None:
  // the search runs until a cage is found or every site is tried.
  std::function<bool()> stop;
  // At most this many attempts (0: no bound); the search ends before the next one. Unlike a time
  // budget in `stop`, it ends every run at the same attempt on any machine.
  std::size_t max_attempts = 0;
  // Read as each attempt ends (milliseconds from any fixed origin), into Attempt::end_ms; none:
  // attempts carry no time. The caller's clock: the search itself measures nothing.
  std::function<double()> clock;
};

// Why an attempt ended.
enum class AttemptOutcome {
  kNoFreeStart,   // no collision-free start pose along -V1
  kNoContact,     // the approach met nothing within max_approach
  kPenetration,   // the final configuration penetrates more than max_penetration
  kHandsCollide,  // two hands: the grippers overlap each other
  kNotOpposed,    // two hands: the approach directions are less than min_hand_angle apart
  kNoCagingLoop,  // a hand closed where its pad corners bound no window (robots/no_caging_loop.hpp)
  kNotVerified,   // the verifier refused the loop
  kCaged,         // the verifier accepted the loop
};

struct Attempt {
  std::size_t site = 0;  // edge index (region-based) or loop vertex index (loop-based)
  int trial = 0;
  std::vector<Vec3> v1;            // approach direction per hand
  std::vector<Vec3> v2;            // closing direction per hand
  std::vector<GripperPose> poses;  // final pose per hand (empty when no start was found)
  double penetration = 0;
  AttemptOutcome outcome = AttemptOutcome::kNoFreeStart;
  double end_ms = 0;  // SynthesisOptions::clock when the attempt ended (0 without a clock)
};

// What ended a search before it found a cage or tried every site.
enum class SearchStop {
  kNone,           // nothing: the search ran its course
  kAttemptBudget,  // SynthesisOptions::max_attempts attempts were made
  kStopCondition,  // SynthesisOptions::stop said so (a time budget, an interruption)
};

struct SynthesisResult {
  bool caged = false;
  std::vector<GripperPose> poses;  // the caging configuration, one pose per hand
  Loop loop;                       // its caging loop
  std::vector<Attempt> attempts;   // every attempt, in order
  SearchStop stop = SearchStop::kNone;
  bool stopped() const { return stop != SearchStop::kNone; }
};

// Asked before each attempt: true when the search must end there, with result.stop saying why
// (the attempt budget is spent, or options.stop says so); stays true once it is.
bool search_must_stop(const SynthesisOptions& options, SynthesisResult& result);

// The edges G_c of Algorithm 5 as point pairs: the edges of p for a neck (p_prime empty);
// otherwise the edges shared by p and p_prime and the edges of p or p_prime with exactly one end
// point among the shared vertices. Vertices are shared when equal within 1e-12.
std::vector<std::pair<Vec3, Vec3>> cageable_edges(const Polyline& p, const Polyline& p_prime);

// Algorithm 6 for one edge (a, b): up to tries_per_edge random approach directions V1 orthogonal
// to the edge at its midpoint M, V2 = e x V1; with two hands the second V1 is at an angle in
// [min_hand_angle, pi] from the first, exactly pi on the even tries (0, 2, ...). Each hand aims at
// the middle of the object's chord through M along its V2 (chord_middle), so the object sits
// centred between the open fingers. Attempts are appended to `result`; returns true when a verified
// configuration was stored in it. Angles are drawn from `rng` as raw 53-bit fractions (no library
// distribution), so a seed gives the same directions everywhere.
bool cage_around_edge(GripperWorld& world, const Vec3& a, const Vec3& b, std::size_t site,
                      const LoopVerifier& verify, const SynthesisOptions& options,
                      std::mt19937_64& rng, SynthesisResult& result);

// The centre of one hand's window when closed, in the palm frame: the middle of the bounding box
// of the caging loop's tool points at phi_min, on the palm's mid-plane (z = 0); the origin when
// the description bounds no window closed.
Vec3 closed_window_centre(const GripperModel& model);

// Algorithm 6 for an edge (a, b) of a handle's interior loop h, one hand: the even tries are
// cage_around_edge's (approach along V1 until contact, close until contact: the fingers close on
// the tube), the odd tries place the edge's middle at closed_window_centre with the palm's z axis
// along the edge (V1 at a random angle about it, V2 = e x V1) and close the open hand from there
// until contact, so that the fingers close past the tube, around it; an odd try whose open hand
// (phi_max, as the opened-gripper control opens it) meets the object ends kNoFreeStart. One random
// angle per try, from `rng` as cage_around_edge draws them. Two hands: cage_around_edge.
bool cage_through_handle(GripperWorld& world, const Vec3& a, const Vec3& b, std::size_t site,
                         const LoopVerifier& verify, const SynthesisOptions& options,
                         std::mt19937_64& rng, SynthesisResult& result);

// The width of the object's cross-section through the midpoint M of edge (a, b) orthogonal to
// the edge: the longest of 8 chords through M in directions evenly spaced in that plane
// (chord_middle's ray tests); infinity when M is not inside the object.
double cross_section_width(GripperWorld& world, const Vec3& a, const Vec3& b);

// Algorithm 5: cage_around_edge over `edges` in the given order until one edge succeeds, with
// one std::mt19937_64 seeded by options.seed. Attempt sites are indices into `edges`.
SynthesisResult region_based_synthesis(GripperWorld& world,
                                       const std::vector<std::pair<Vec3, Vec3>>& edges,
                                       const LoopVerifier& verify, const SynthesisOptions& options);

// Algorithm 5 over cageable_edges(p, p_prime), in path order.
SynthesisResult region_based_synthesis(GripperWorld& world, const Polyline& p,
                                       const Polyline& p_prime, const LoopVerifier& verify,
                                       const SynthesisOptions& options);

// Algorithm 4: for each vertex v of the approximate closed loop `approximate` (first point not
// repeated at the end), V1 = projection of the loop's centre of mass onto the plane of v, minus
// v; V2 orthogonal to V1 in that plane; the gripper approaches along V1, aimed at the middle
// of the object's chord along V2 through the projected centre (chord_middle).
// The plane through v is parallel to the loop's least-squares plane: the plane of v and its two
// neighbours, as the paper has it, is ill-conditioned where they are nearly collinear, which a
// finely sampled surface loop mostly is. With two hands the second hand approaches from the
// opposite vertex.
SynthesisResult loop_based_synthesis(GripperWorld& world, const Polyline& approximate,
                                     const LoopVerifier& verify, const SynthesisOptions& options);

// True when some box of gripper a overlaps some box of gripper b (boxes_overlap).
bool grippers_overlap(const GripperModel& model, const GripperPose& a, const GripperPose& b);

}  // namespace cagebench
