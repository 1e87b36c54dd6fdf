// Flat discs at a neck's ends (docs/conditions.md, the disc condition): the disc radius R(u) on
// the spool and the plate dumbbell against their analytic sizes, and certificates that need it:
// a spool's barrel loop certified by the flanges' discs, refused when the flanges are smaller
// than the loop, and thick cylinders for loops with gaps.

#include "cagebench/base/error.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/certificate/caging_loops.hpp"
#include "cagebench/certificate/certificate.hpp"
#include "cagebench/features/necks.hpp"
#include "cagebench/geometry/disc_radius.hpp"
#include "cagebench/mesh/procedural.hpp"
#include "cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace {

using namespace cagebench;

// The neck along the z axis from the bottom wide part's mid-plane to the top one's.
Neck axis_neck(const ProceduralObject& o, double claimed_epsilon) {
  const double z0 = o.sizes.at("disc_centre_height");
  const double z1 = o.sizes.at("height") - z0;
  Neck neck;
  for (int i = 0; i <= 20; ++i) neck.path.push_back(Vec3(0, 0, z0 + (z1 - z0) * i / 20.0));
  neck.d = o.sizes.at("ball_radius");
  neck.epsilon = claimed_epsilon;
  return neck;
}

// A horizontal circle of `radius` about the z axis at height z, cut into `pieces` tool curves
// with gaps of length about `gap` between them (one closed tool curve when gap is 0).
Loop circle_loop(double radius, double z, double gap = 0, int pieces = 2) {
  const int n = 96;
  Loop loop;
  if (gap == 0) {
    Polyline tool;
    for (int i = 0; i <= n; ++i) {
      const double a = 2 * M_PI * (i % n) / n;
      tool.push_back(Vec3(radius * std::cos(a), radius * std::sin(a), z));
    }
    loop.tools.push_back(tool);
    return loop;
  }
  const double gap_angle = 2 * std::asin(gap / (2 * radius));
  for (int k = 0; k < pieces; ++k) {
    const double a0 = 2 * M_PI * k / pieces, a1 = 2 * M_PI * (k + 1) / pieces - gap_angle;
    Polyline tool;
    for (int i = 0; i <= n / pieces; ++i) {
      const double a = a0 + (a1 - a0) * i / (n / pieces);
      tool.push_back(Vec3(radius * std::cos(a), radius * std::sin(a), z));
    }
    loop.tools.push_back(tool);
  }
  return loop;
}

TEST(DiscRadius, PlateCentreHoldsTheSquaresInscribedCircle) {
  const ProceduralObject o = make_procedural("plate_dumbbell");
  const SurfaceQueries surface(o.mesh);
  const double w = o.sizes.at("plate_width"), t = o.sizes.at("plate_thickness");
  const Vec3 centre(0, 0, t / 2);
  // In the plate's mid-plane the disc reaches the side faces at w / 2 (exactly: the plate is a
  // box); normal to it, the bottom face at t / 2.
  EXPECT_NEAR(disc_radius(surface, centre, Vec3::UnitZ()), w / 2, 1e-9);
  EXPECT_LE(disc_radius(surface, centre, Vec3::UnitZ()), w / 2);
  EXPECT_NEAR(disc_radius(surface, centre, Vec3::UnitX()), t / 2, 1e-9);
  // A cylinder half as thick as the plate still fits; one thicker than the plate does not.
  EXPECT_NEAR(disc_radius(surface, centre, Vec3::UnitZ(), t / 4), w / 2, 1e-9);
  EXPECT_EQ(disc_radius(surface, centre, Vec3::UnitZ(), t), 0);
  // The search over normals finds the plate's plane: R within 5% of the analytic w / 2, never
  // above it.
  const Disc disc = largest_disc(surface, centre);
  EXPECT_GT(disc.radius, 0.95 * w / 2);
  EXPECT_LE(disc.radius, w / 2);
  EXPECT_GT(std::abs(disc.normal.z()), 0.99);
  // Far more than the ball the plate holds.
  EXPECT_NEAR(surface.distance(centre), t / 2, 1e-9);
}

TEST(DiscRadius, SpoolFlangeCentreHoldsTheFlange) {
  const ProceduralObject o = make_procedural("spool");
  const SurfaceQueries surface(o.mesh);
  const double rf = o.sizes.at("flange_radius");
  const Vec3 centre(0, 0, o.sizes.at("disc_centre_height"));
  const Disc disc = largest_disc(surface, centre);
  // The flange is a 64-gon: its inscribed circle is cos(pi / 64) rf.
  EXPECT_NEAR(disc.radius, std::cos(M_PI / 64) * rf, 1e-6 * rf);
  // On the barrel's axis the widest disc is the barrel's cross-section (a polygon's inscribed
  // circle is at most the radius).
  const Disc barrel = largest_disc(surface, Vec3(0, 0, o.sizes.at("height") / 2));
  EXPECT_LE(barrel.radius, o.sizes.at("barrel_radius"));
  EXPECT_GT(barrel.radius, 0.95 * o.sizes.at("barrel_radius"));
}

TEST(DiscRadius, ManyPointsMatchOneByOne) {
  const ProceduralObject o = make_procedural("spool");
  const SurfaceQueries surface(o.mesh);
  std::vector<Vec3> points;
  for (int i = 0; i < 20; ++i) points.push_back(Vec3(0.001 * i, 0, 0.0005 + 0.002 * i));
  const std::vector<Disc> all = largest_discs(surface, points);
  ASSERT_EQ(all.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_EQ(all[i].radius, largest_disc(surface, points[i]).radius) << i;
}

TEST(DiscCondition, SpoolBarrelLoopIsCagedByTheFlanges) {
  const ProceduralObject o = make_procedural("spool");
  const double rb = o.sizes.at("barrel_radius");
  const Neck neck = axis_neck(o, o.sizes.at("ball_radius"));
  const Loop loop = circle_loop(1.2 * rb, o.sizes.at("height") / 2);
  const Certificate c = verify_neck(o.mesh, loop, neck);
  EXPECT_TRUE(c.caged()) << (c.reasons.empty() ? "" : c.reasons.front());
  EXPECT_EQ(to_string(c.theorem), "Theorem 2 (disc)");
  // Neither of Theorem 2's balls blocks the ends: the flange is 1 mm thick.
  EXPECT_GT(c.diam_S, c.d);
  EXPECT_GT(c.rho, c.d);
  ASSERT_TRUE(c.disc_checked);
  for (int e = 0; e < 2; ++e) {
    EXPECT_EQ(c.end_block[e], EndBlock::kDisc);
    EXPECT_GT(c.end_discs[e].radius, c.diam_S);
    EXPECT_LE(c.end_discs[e].radius, o.sizes.at("flange_radius"));
  }
}

TEST(DiscCondition, FlangesSmallerThanTheLoopLeaveItUndecided) {
  const ProceduralObject big = make_procedural("spool");
  const double rb = big.sizes.at("barrel_radius");
  // Flanges of radius 2 rb: wider than the barrel, narrower than the loop's diam(S(l)) = 2.4 rb.
  const ProceduralObject small = make_procedural("spool", {{"flange_radius", 2 * rb}});
  const Neck neck = axis_neck(small, small.sizes.at("ball_radius"));
  const Loop loop = circle_loop(1.2 * rb, small.sizes.at("height") / 2);
  const Certificate c = verify_neck(small.mesh, loop, neck);
  EXPECT_FALSE(c.caged());
  EXPECT_FALSE(c.theorem.disc);
  ASSERT_EQ(c.reasons.size(), 1u);
  EXPECT_NE(c.reasons[0].find("disc condition"), std::string::npos) << c.reasons[0];
  for (int e = 0; e < 2; ++e) {
    EXPECT_EQ(c.end_block[e], EndBlock::kNone);
    EXPECT_LE(c.end_discs[e].radius, 2 * rb);
    EXPECT_LT(c.end_discs[e].radius, c.disc_needed);
  }
}

TEST(DiscCondition, GapsNeedACylinderAsThickAsHalfTheGap) {
  const ProceduralObject o = make_procedural("spool");
  const double rb = o.sizes.at("barrel_radius"), t = o.sizes.at("flange_thickness");
  const Neck neck = axis_neck(o, o.sizes.at("ball_radius"));
  // Gaps of 0.6 t: the cylinders of half height 0.3 t fit in the flanges, and every gap point is
  // within 0.3 t < epsilon = t / 2 of the tools (Corollary 1's sharp gap condition).
  const Certificate narrow =
      verify_neck(o.mesh, circle_loop(1.2 * rb, o.sizes.at("height") / 2, 0.6 * t), neck);
  EXPECT_TRUE(narrow.caged()) << (narrow.reasons.empty() ? "" : narrow.reasons.front());
  EXPECT_EQ(to_string(narrow.theorem), "Theorem 2 (disc) with Corollary 1 (gap reach)");
  EXPECT_NEAR(narrow.end_discs[0].half_thickness, 0.5 * narrow.gap, 1e-12);
  // Gaps of 1.2 t: no cylinder of half height 0.6 t fits in a flange 1 t thick.
  const Certificate wide =
      verify_neck(o.mesh, circle_loop(1.2 * rb, o.sizes.at("height") / 2, 1.2 * t), neck);
  EXPECT_FALSE(wide.caged());
  for (int e = 0; e < 2; ++e) {
    EXPECT_EQ(wide.end_block[e], EndBlock::kNone);
    // Only cylinders across the flange fit, as wide as the flange is thick.
    EXPECT_LE(wide.end_discs[e].radius, t);
    EXPECT_LT(wide.end_discs[e].radius, wide.disc_needed);
  }
}

TEST(DiscCondition, BallBlockedNecksKeepTheirTheorem) {
  // The dumbbell's balls block its ends: the disc condition is not tried.
  const ProceduralObject o = make_procedural("dumbbell");
  const double R = o.sizes.at("wide_radius"), r = o.sizes.at("neck_radius");
  Neck neck;
  for (int i = 0; i <= 10; ++i)
    neck.path.push_back(Vec3(0, 0, R + (o.sizes.at("height") - 2 * R) * i / 10.0));
  neck.d = 0.99 * R;
  neck.epsilon = 0.99 * r;
  const Certificate c = verify_neck(o.mesh, circle_loop(1.3 * r, o.sizes.at("height") / 2), neck);
  EXPECT_TRUE(c.caged());
  EXPECT_EQ(to_string(c.theorem), "Theorem 2");
  EXPECT_FALSE(c.disc_checked);
}

TEST(DiscCondition, SurfaceLoopAroundTheSpoolBarrelIsCertified) {
  const ProceduralObject o = make_procedural("spool");
  const SurfaceGraph graph(o.mesh);
  const SurfaceQueries surface(o.mesh);
  const Neck neck = axis_neck(o, o.sizes.at("ball_radius"));
  CagingLoopOptions options;
  options.start = Vec3(o.sizes.at("barrel_radius"), 0, o.sizes.at("height") / 2);
  const FeatureLoop loop = neck_caging_loop(graph, surface, neck, options);
  ASSERT_TRUE(loop.found) << loop.reason;
  EXPECT_TRUE(loop.certificate.caged());
  EXPECT_EQ(to_string(loop.certificate.theorem), "Theorem 2 (disc)");
  EXPECT_LT(loop.certificate.diam_S, 2.2 * o.sizes.at("barrel_radius"));
  // The same loop on a spool whose flanges (radius 1.5 rb) are smaller than the loop: undecided.
  const ProceduralObject small =
      make_procedural("spool", {{"flange_radius", 1.5 * o.sizes.at("barrel_radius")}});
  const Certificate refused = verify_neck(small.mesh, loop.loop, neck);
  EXPECT_FALSE(refused.caged());
  EXPECT_FALSE(refused.theorem.disc);
}

TEST(DiscCondition, SurfaceLoopAroundThePlateDumbbellBarIsCertified) {
  const ProceduralObject o = make_procedural("plate_dumbbell");
  const SurfaceGraph graph(o.mesh);
  const SurfaceQueries surface(o.mesh);
  const Neck neck = axis_neck(o, o.sizes.at("ball_radius"));
  CagingLoopOptions options;
  options.start = Vec3(o.sizes.at("bar_radius"), 0, o.sizes.at("height") / 2);
  const FeatureLoop loop = neck_caging_loop(graph, surface, neck, options);
  ASSERT_TRUE(loop.found) << loop.reason;
  EXPECT_EQ(to_string(loop.certificate.theorem), "Theorem 2 (disc)");
  for (int e = 0; e < 2; ++e) {
    EXPECT_GT(loop.certificate.end_discs[e].radius, 0.95 * o.sizes.at("disc_radius"));
    EXPECT_LE(loop.certificate.end_discs[e].radius, o.sizes.at("disc_radius"));
  }
}

TEST(DiscCondition, TheoremNamesRoundTrip) {
  for (const char* name : {"Theorem 2 (disc)", "Theorem 2 (reach) (disc)",
                           "Theorem 2 (disc) with Corollary 1 (gap reach)"})
    EXPECT_EQ(to_string(theorem_from_string(name)), name);
  EXPECT_TRUE(theorem_from_string("Theorem 2 (disc)").disc);
  EXPECT_THROW(theorem_from_string("Theorem 2 (disc) (reach)"), InputError);
}

// The disc-ended necks of `report`, by index.
std::vector<std::size_t> disc_ended(const NeckReport& report) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < report.necks.size(); ++i)
    if (report.details[i].disc_ended) out.push_back(i);
  return out;
}

// The first disc-ended neck joins the two thin wide parts (their mid-planes within their
// thickness, near the axis) through the narrow part, holds the analytic disc within 5% at both
// ends and its surface loop around the narrow part is certified by the disc condition.
void expect_disc_neck_between_the_ends(const ProceduralObject& o, const std::string& thickness) {
  const NeckReport report = find_necks(o.mesh);
  const std::vector<std::size_t> discs = disc_ended(report);
  ASSERT_EQ(discs.size(), 1u) << o.recipe;
  const Neck& neck = report.necks[discs[0]];
  const NeckDetail& detail = report.details[discs[0]];
  const double t = o.sizes.at(thickness), height = o.sizes.at("height");
  const double low = std::min(neck.path.front().z(), neck.path.back().z());
  const double high = std::max(neck.path.front().z(), neck.path.back().z());
  EXPECT_LT(low, t) << o.recipe;
  EXPECT_GT(high, height - t) << o.recipe;
  for (const Vec3& end : {neck.path.front(), neck.path.back()})
    EXPECT_LT(std::hypot(end.x(), end.y()), 0.25 * o.sizes.at("disc_radius")) << o.recipe;
  // The loop grows from the middle of the narrow part.
  EXPECT_GT(detail.narrow_point.z(), 0.25 * height) << o.recipe;
  EXPECT_LT(detail.narrow_point.z(), 0.75 * height) << o.recipe;
  for (const Disc& disc : detail.end_discs) {
    EXPECT_GT(disc.radius, 0.75 * o.sizes.at("disc_radius")) << o.recipe;
    EXPECT_LE(disc.radius, o.sizes.at("disc_radius")) << o.recipe;
  }
  // The balls there are tiny (at most the part's thickness; more than half of it only where the
  // narrow part stands on the thin one).
  EXPECT_LT(neck.d, o.sizes.at(thickness)) << o.recipe;
  const SurfaceGraph graph(o.mesh);
  const SurfaceQueries surface(o.mesh);
  CagingLoopOptions options;
  options.start = detail.narrow_point;
  const FeatureLoop loop = neck_caging_loop(graph, surface, neck, options);
  ASSERT_TRUE(loop.found) << o.recipe << ": " << loop.reason;
  EXPECT_EQ(to_string(loop.certificate.theorem), "Theorem 2 (disc)") << o.recipe;
}

TEST(DiscEndedNecks, SpoolHasOneAroundItsBarrel) {
  expect_disc_neck_between_the_ends(make_procedural("spool"), "flange_thickness");
}

TEST(DiscEndedNecks, PlateDumbbellHasOneAlongItsBar) {
  expect_disc_neck_between_the_ends(make_procedural("plate_dumbbell"), "plate_thickness");
}

TEST(DiscEndedNecks, WineGlassStemJoinsFootAndBowlBottom) {
  const ProceduralObject o = make_procedural("wineglass");
  const NeckReport report = find_necks(o.mesh);
  // The first (most persistent) disc-ended neck joins foot and bowl; others reach into the wall.
  const std::vector<std::size_t> discs = disc_ended(report);
  ASSERT_FALSE(discs.empty());
  const Neck& neck = report.necks[discs[0]];
  const NeckDetail& detail = report.details[discs[0]];
  const double foot = o.sizes.at("stem_bottom"), bowl = o.sizes.at("stem_top");
  const double low = std::min(neck.path.front().z(), neck.path.back().z());
  const double high = std::max(neck.path.front().z(), neck.path.back().z());
  EXPECT_LT(low, foot);   // in the foot
  EXPECT_GT(high, bowl);  // in the bowl's flat bottom
  EXPECT_LT(high, bowl + o.sizes.at("wall_thickness"));
  EXPECT_GT(detail.narrow_point.z(), foot);
  EXPECT_LT(detail.narrow_point.z(), bowl);
  const SurfaceGraph graph(o.mesh);
  const SurfaceQueries surface(o.mesh);
  CagingLoopOptions options;
  options.start = detail.narrow_point;
  const FeatureLoop loop = neck_caging_loop(graph, surface, neck, options);
  ASSERT_TRUE(loop.found) << loop.reason;
  EXPECT_EQ(to_string(loop.certificate.theorem), "Theorem 2 (disc)");
  EXPECT_LT(loop.certificate.diam_S, 3 * o.sizes.at("stem_radius"));
}

TEST(DiscEndedNecks, BallEndedNecksAreTheSameWithOrWithoutThem) {
  for (const std::string recipe : {"dumbbell", "queen"}) {
    const SurfaceMesh mesh = make_procedural(recipe).mesh;
    const NeckReport with = find_necks(mesh);
    NeckOptions without_discs;
    without_discs.disc_ends = false;
    const NeckReport without = find_necks(mesh, without_discs);
    ASSERT_GE(with.necks.size(), without.necks.size()) << recipe;
    ASSERT_FALSE(without.necks.empty()) << recipe;
    for (std::size_t i = 0; i < without.necks.size(); ++i) {
      EXPECT_FALSE(with.details[i].disc_ended) << recipe;
      EXPECT_EQ(with.necks[i].path, without.necks[i].path) << recipe;
      EXPECT_EQ(with.necks[i].d, without.necks[i].d) << recipe;
      EXPECT_EQ(with.necks[i].epsilon, without.necks[i].epsilon) << recipe;
    }
    for (std::size_t i = without.necks.size(); i < with.necks.size(); ++i)
      EXPECT_TRUE(with.details[i].disc_ended) << recipe;
  }
}

TEST(DiscEndedNecks, LoopsCommandCertifiesTheSpoolAndVerifyAgrees) {
  const std::string dir = cagebench::testing::fresh_temp_dir("disc_loops_cli");
  const std::string scene = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/spool.json";
  const auto necks = cagebench::testing::run_cagebench("necks --json " + scene, 300);
  ASSERT_EQ(necks.exit_code, 0) << necks.err;
  const auto nj = nlohmann::json::parse(necks.out);
  ASSERT_FALSE(nj["necks"].empty());
  EXPECT_TRUE(nj["necks"][0]["disc_ended"]);
  EXPECT_EQ(nj["necks"][0]["end_discs"].size(), 2u);
  const auto r =
      cagebench::testing::run_cagebench("loops --json --out " + dir + "/loops.json " + scene, 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j["loops"].empty());
  EXPECT_EQ(j["loops"][0]["certificate"]["verdict"], "caged");
  EXPECT_EQ(j["loops"][0]["certificate"]["theorem"], "Theorem 2 (disc)");
  ASSERT_EQ(cagebench::testing::run_cagebench("object " + scene + " --out " + dir + "/spool.off")
                .exit_code,
            0);
  const auto v =
      cagebench::testing::run_cagebench("verify --json --mesh " + dir + "/spool.off --loop " + dir +
                                        "/loops.json --neck " + dir + "/loops.json");
  ASSERT_EQ(v.exit_code, 0) << v.err;
  const auto vj = nlohmann::json::parse(v.out);
  EXPECT_EQ(vj["verdict"], "caged");
  EXPECT_EQ(vj["theorem"], "Theorem 2 (disc)");
  EXPECT_EQ(vj["disc"]["ends"][0]["blocked_by"], "disc");
  // The same loop on a spool whose flanges are smaller than the loop: undecided, exit 0.
  ASSERT_EQ(cagebench::testing::run_cagebench("object spool --param flange_radius=0.015 --out " +
                                              dir + "/small.off")
                .exit_code,
            0);
  const auto small =
      cagebench::testing::run_cagebench("verify --mesh " + dir + "/small.off --loop " + dir +
                                        "/loops.json --neck " + dir + "/loops.json");
  ASSERT_EQ(small.exit_code, 0) << small.err;
  EXPECT_NE(small.out.find("verdict: undecided"), std::string::npos) << small.out;
  EXPECT_NE(small.out.find("disc condition"), std::string::npos) << small.out;
}

}  // namespace
