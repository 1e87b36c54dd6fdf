// The household mug (hole 2.4 cm across, tube 8 mm) searched through its handle by one PR2 hand.
// The pads closed on the tube leave a gap at least the tube's width, whose middle reaches at
// least the tube's radius from the tool curves, farther than h's epsilon_h (at most that radius):
// no such loop is certified. The hand's window and gap alone do not rule the handle out (the
// cageability check says possible), yet no attempt that links h closes its pads closer than the
// tube's width: the fingers do not pass around the tube through the hole (docs/handles.md).

#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/certificate/certificate.hpp"
#include "cagebench/certificate/loop.hpp"
#include "cagebench/features/handles.hpp"
#include "cagebench/geometry/linking.hpp"
#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/mesh/procedural.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/robots/no_caging_loop.hpp"
#include "cagebench/sim/certified_synthesis.hpp"
#include "cagebench/sim/world.hpp"
#include "cagebench/tests/cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace cagebench {
namespace {

constexpr double kTubeRadius = 0.004;  // handle_thickness / 2 in the scene

struct Household {
  Scene scene;
  SurfaceMesh mesh;
  GripperModel model;
  SceneSynthesis synthesis;
};

// The scene's synthesis with 6 tries per site and no time limit: the same attempts on any
// machine.
const Household& household() {
  static const Household s = [] {
    Household m;
    m.scene = load_scene(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/mug_household_handle.json");
    m.mesh = scene_object_mesh(m.scene);
    m.model = load_gripper(default_gripper_path());
    SceneSynthesisOptions options;
    options.tries_per_edge = 6;
    options.time_limit = 3600;
    m.synthesis = synthesize_scene(m.scene, m.mesh, m.model, options);
    return m;
  }();
  return s;
}

TEST(HandleHousehold, TheHandIsSearchedAndNoAttemptIsCertified) {
  const Household& s = household();
  ASSERT_EQ(s.synthesis.features.size(), 1u);
  ASSERT_TRUE(is_handle(s.synthesis.features.front()));
  const auto& h = std::get<HandleFeature>(s.synthesis.features.front()).interior;
  EXPECT_GT(h.clearance, 0.0);
  EXPECT_LT(h.clearance, kTubeRadius);  // h lies in the tube: epsilon_h below its radius

  const CertifiedSynthesis& c = s.synthesis.synthesis;
  ASSERT_EQ(c.cageability.size(), 1u);
  EXPECT_TRUE(c.cageability[0].handle);
  // The window holds points epsilon_h clear and the pads close to touching: not ruled out.
  EXPECT_EQ(c.cageability[0].verdict, CageabilityVerdict::kPossible);
  EXPECT_FALSE(c.result.caged);
  EXPECT_FALSE(c.result.stopped());
  EXPECT_GT(c.result.attempts.size(), 100u);
  for (const Certificate& refused : c.certificates) EXPECT_FALSE(refused.caged());
  // The tries that open the hand about the tube at the centre of its window find it in
  // collision at every finger angle, closed too: the fingers do not fit through the hole.
  int centred = 0, centred_free = 0;
  for (const Attempt& a : c.result.attempts) {
    if (a.trial % 2 == 0) continue;
    ++centred;
    if (a.outcome != AttemptOutcome::kNoFreeStart) ++centred_free;
  }
  EXPECT_GT(centred, 0);
  EXPECT_LT(centred_free, centred / 10);
}

TEST(HandleHousehold, NoHandAroundTheTubeClosesItsPadsCloserThanTheTube) {
  const Household& s = household();
  const Polyline& h = std::get<HandleFeature>(s.synthesis.features.front()).interior.points;
  int linked = 0, pinched = 0;
  double least_linked_reach = std::numeric_limits<double>::infinity();
  for (const Attempt& a : s.synthesis.synthesis.result.attempts) {
    if (a.poses.size() != 1 || a.penetration > 1e-3) continue;
    Loop loop;
    try {
      loop = caging_loop(s.model, a.poses[0]);
    } catch (const NoCagingLoop&) {
      continue;
    }
    const LinkingResult lk = linking_number(loop_polygon(loop), h);
    if (lk.curves_intersect || lk.linking_number == 0) continue;
    ++linked;
    least_linked_reach = std::min(least_linked_reach, gap_reach(loop));
    if (longest_gap(loop) >= 2 * kTubeRadius * 0.98) ++pinched;
  }
  ASSERT_GT(linked, 0);  // the tube was in the window of some hands
  // Every hand around the tube has its pads at least the tube's width apart (2% for the
  // faceting of the tube): the gap reaches at least about the tube's radius from the tools.
  EXPECT_EQ(pinched, linked);
  EXPECT_GE(least_linked_reach, 0.98 * kTubeRadius);
}

// The handle check is the window and gap check with epsilon_h: a torus whose tube is thicker than
// anything the PR2's window holds (h about 60 mm clear, the window at most about 50 mm) is ruled
// out for one hand with a handle's reason; the household tube is not; two hands are not checked.
TEST(HandleHousehold, CageabilityBoundsTheWindowAgainstEpsilonH) {
  const GripperModel model = load_gripper(default_gripper_path());
  const auto feature_of = [](const SurfaceMesh& mesh) {
    const HandleAnalysis a = find_handles(mesh);
    EXPECT_EQ(a.interior.size(), 1u);
    HandleFeature f;
    f.interior = a.interior.at(0);
    return CagingFeature{f};
  };
  const SurfaceMesh thick =
      make_procedural("torus", {{"major_radius", 0.3}, {"minor_radius", 0.12}}).mesh;
  const SurfaceQueries thick_queries(thick);
  const CagingFeature thick_handle = feature_of(thick);
  const Cageability one = feature_cageability(model, thick_queries, thick_handle, 1);
  EXPECT_TRUE(one.handle);
  EXPECT_GT(one.epsilon, 0.055);
  EXPECT_EQ(one.verdict, CageabilityVerdict::kWindowTooSmall);
  EXPECT_LT(one.window_reach, one.epsilon);
  EXPECT_EQ(cageability_reason(one).rfind("handle epsilon_h ", 0), 0u) << cageability_reason(one);
  EXPECT_EQ(feature_cageability(model, thick_queries, thick_handle, 2).verdict,
            CageabilityVerdict::kNotChecked);

  const Household& s = household();
  const SurfaceQueries queries(s.mesh);
  EXPECT_EQ(feature_cageability(model, queries, s.synthesis.features.front(), 1).verdict,
            CageabilityVerdict::kPossible);
}

TEST(HandleHousehold, TheCommandSaysWhyNotCaged) {
  const std::string scene = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/mug_household_handle.json";
  const auto run = testing::run_cagebench("synth " + testing::shell_quote(scene) +
                                          " --tries 2 --time-limit 600 --json");
  ASSERT_EQ(run.exit_code, 3) << run.err;  // no attempt certified
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["caged"], false);
  EXPECT_EQ(j["feature"], "handle");
  EXPECT_EQ(j["cageability"][0]["verdict"], "possible");
}

}  // namespace
}  // namespace cagebench
