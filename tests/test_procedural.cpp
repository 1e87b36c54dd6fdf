// Procedural recipes: every recipe gives one solid surface (closed, manifold, outward, free of
// self-intersections, checked with CGAL exact predicates) whose volume matches the analytic one.

#include "cagebench/base/error.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/procedural.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>

namespace cagebench {
namespace {

constexpr double kPi = std::numbers::pi;

// 2 - 2 genus for a closed connected surface.
long euler_characteristic(const SurfaceMesh& mesh) {
  std::set<std::pair<int, int>> edges;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(f[k], f[(k + 1) % 3]));
  return static_cast<long>(mesh.vertices.size()) - static_cast<long>(edges.size()) +
         static_cast<long>(mesh.faces.size());
}

// Smallest and largest distance from the z axis among vertices with z0 <= z <= z1.
std::pair<double, double> radius_range(const SurfaceMesh& mesh, double z0, double z1) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const auto& v : mesh.vertices)
    if (v.z() >= z0 && v.z() <= z1) {
      const double r = std::hypot(v.x(), v.y());
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
  return {lo, hi};
}

const std::map<std::string, int> kGenus{{"dumbbell", 0}, {"torus", 1},     {"bottle", 0},
                                        {"queen", 0},    {"goblet", 0},    {"table", 0},
                                        {"monitor", 0},  {"mug", 1},       {"two_rings", 2},
                                        {"spool", 0},    {"wineglass", 0}, {"plate_dumbbell", 0}};

class EveryRecipe : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryRecipe, IsOneSolidSurfaceWithTheAnalyticVolume) {
  const ProceduralObject object = make_procedural(GetParam());
  EXPECT_EQ(object.recipe, GetParam());
  const MeshReport report = analyze_mesh(object.mesh);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.manifold);
  EXPECT_TRUE(report.consistently_oriented);
  EXPECT_TRUE(report.outward);
  EXPECT_FALSE(report.self_intersecting);
  EXPECT_EQ(report.degenerate_faces, 0u);
  EXPECT_EQ(report.duplicate_vertices, 0u);
  EXPECT_EQ(report.components, 1u);
  EXPECT_TRUE(is_solid_surface(report));
  EXPECT_EQ(euler_characteristic(object.mesh), 2 - 2 * kGenus.at(GetParam()));
  EXPECT_GE(report.faces, 2000u);
  EXPECT_LE(report.faces, 20000u);
  EXPECT_GT(object.analytic_volume, 0);
  EXPECT_NEAR(report.volume, object.analytic_volume, 0.01 * object.analytic_volume);
}

TEST_P(EveryRecipe, RecordsItsSizesAndParameters) {
  const ProceduralObject object = make_procedural(GetParam());
  EXPECT_EQ(object.params, procedural_defaults(GetParam()));
  for (const char* key : {"height", "neck_radius"}) {
    ASSERT_TRUE(object.sizes.count(key)) << key;
    EXPECT_GT(object.sizes.at(key), 0) << key;
  }
  const Box box = bounding_box(object.mesh);
  EXPECT_NEAR(box.min.z(), 0, 1e-12);  // every object stands on z = 0
  EXPECT_NEAR(box.size().z(), object.sizes.at("height"), 1e-9);
  // The neck fits a gripper: radius 5 mm to 2 cm.
  EXPECT_GE(object.sizes.at("neck_radius"), 0.005);
  EXPECT_LE(object.sizes.at("neck_radius"), 0.02);
}

TEST_P(EveryRecipe, IsDeterministic) {
  const ProceduralObject a = make_procedural(GetParam());
  const ProceduralObject b = make_procedural(GetParam());
  EXPECT_EQ(a.mesh.faces, b.mesh.faces);
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  for (std::size_t i = 0; i < a.mesh.vertices.size(); ++i)
    ASSERT_EQ(a.mesh.vertices[i], b.mesh.vertices[i]) << i;
  EXPECT_EQ(a.analytic_volume, b.analytic_volume);
  EXPECT_EQ(a.sizes, b.sizes);
}

TEST_P(EveryRecipe, RejectsBadParameters) {
  const std::string recipe = GetParam();
  const std::string first = procedural_defaults(recipe).begin()->first;
  EXPECT_THROW(make_procedural(recipe, {{"no_such_parameter", 1.0}}), InputError);
  EXPECT_THROW(make_procedural(recipe, {{first, std::nan("")}}), InputError);
  EXPECT_THROW(make_procedural(recipe, {{first, std::numeric_limits<double>::infinity()}}),
               InputError);
  EXPECT_THROW(make_procedural(recipe, {{first, -0.01}}), InputError);
  EXPECT_THROW(make_procedural(recipe, {}, -1), InputError);
  EXPECT_THROW(make_procedural(recipe, {}, 3), InputError);
}

INSTANTIATE_TEST_SUITE_P(Recipes, EveryRecipe, ::testing::ValuesIn(procedural_recipes()));

TEST(Procedural, KnowsTwelveRecipesAndRejectsOthers) {
  EXPECT_EQ(procedural_recipes(),
            (std::vector<std::string>{"dumbbell", "torus", "bottle", "queen", "goblet", "table",
                                      "monitor", "mug", "two_rings", "spool", "wineglass",
                                      "plate_dumbbell"}));
  EXPECT_THROW(make_procedural("teapot"), InputError);
  EXPECT_THROW(procedural_defaults("teapot"), InputError);
}

TEST(Procedural, RejectsInconsistentShapes) {
  EXPECT_THROW(make_procedural("dumbbell", {{"r", 0.05}}), InputError);  // bar as wide as balls
  EXPECT_THROW(make_procedural("torus", {{"minor_radius", 0.09}}), InputError);  // no hole
  EXPECT_THROW(make_procedural("queen", {{"waist_top", 0.09}}),
               InputError);  // heights out of order
  EXPECT_THROW(make_procedural("goblet", {{"wall_thickness", 0.05}}), InputError);
  EXPECT_THROW(make_procedural("table", {{"leg_spacing_x", 0.49}}), InputError);  // legs stick out
  EXPECT_THROW(make_procedural("monitor", {{"column_radius", 0.02}}),
               InputError);                                                     // wider than screen
  EXPECT_THROW(make_procedural("mug", {{"handle_depth", 0.011}}), InputError);  // into the cavity
  EXPECT_THROW(make_procedural("two_rings", {{"spacing", 0.1}}), InputError);   // rings apart
}

TEST(Procedural, DumbbellMatchesBallsAndBar) {
  const double R = 0.05, r = 0.015, L = 0.1;
  const ProceduralObject o = make_procedural("dumbbell");
  EXPECT_EQ(o.params.at("R"), R);
  EXPECT_EQ(o.params.at("r"), r);
  EXPECT_EQ(o.params.at("L"), L);
  // Two balls without the caps the bar replaces, plus the bar between them.
  const double h = std::sqrt(R * R - r * r), cap = R - h;
  const double expected = 2 * (4.0 / 3 * kPi * R * R * R - kPi * cap * cap * (3 * R - cap) / 3) +
                          kPi * r * r * (L + 2 * cap);
  EXPECT_NEAR(o.analytic_volume, expected, 1e-15);
  EXPECT_EQ(o.sizes.at("neck_radius"), r);
  EXPECT_EQ(o.sizes.at("wide_radius"), R);
  EXPECT_EQ(o.sizes.at("bar_length"), L);
  EXPECT_NEAR(o.sizes.at("height"), 4 * R + L, 1e-15);
  // The mesh around the middle of the bar is the bar: every vertex there is at radius r.
  const auto [lo, hi] = radius_range(o.mesh, 2 * R + 0.3 * L, 2 * R + 0.7 * L);
  EXPECT_NEAR(lo, r, 1e-12);
  EXPECT_NEAR(hi, r, 1e-12);
  const double widest = radius_range(o.mesh, 0, 4 * R + L).second;  // a ball's equator
  EXPECT_LE(widest, R + 1e-12);
  EXPECT_GE(widest, R * std::cos(2 * kPi / 64));
}

TEST(Procedural, VolumeConvergesToTheAnalyticValue) {
  for (const std::string recipe : {"dumbbell", "goblet", "torus", "mug"}) {
    const ProceduralObject coarse = make_procedural(recipe, {}, 32);
    const ProceduralObject fine = make_procedural(recipe, {}, 128);
    const double coarse_error = std::abs(signed_volume(coarse.mesh) / coarse.analytic_volume - 1);
    const double fine_error = std::abs(signed_volume(fine.mesh) / fine.analytic_volume - 1);
    EXPECT_LT(fine_error, coarse_error / 3) << recipe;  // second order in the step
    EXPECT_LT(fine_error, 0.002) << recipe;
  }
}

TEST(Procedural, TorusMatchesPappus) {
  const ProceduralObject o =
      make_procedural("torus", {{"major_radius", 0.1}, {"minor_radius", 0.03}});
  EXPECT_NEAR(o.analytic_volume, 2 * kPi * kPi * 0.1 * 0.03 * 0.03, 1e-15);
  EXPECT_NEAR(o.sizes.at("hole_radius"), 0.07, 1e-15);
}

TEST(Procedural, QueenWaistIsNarrowAndWidePartsAreWide) {
  const ProceduralObject o = make_procedural("queen");
  const double waist = o.sizes.at("waist_radius");
  EXPECT_GT(o.sizes.at("base_radius"), 2 * waist);
  EXPECT_GT(o.sizes.at("crown_radius"), 2 * waist);
  const auto [lo, hi] = radius_range(o.mesh, o.sizes.at("waist_bottom"), o.sizes.at("waist_top"));
  EXPECT_NEAR(lo, waist, 1e-12);
  EXPECT_NEAR(radius_range(o.mesh, 0, o.sizes.at("base_height")).second, o.sizes.at("base_radius"),
              1e-12);
  EXPECT_NEAR(radius_range(o.mesh, o.sizes.at("crown_bottom"), o.sizes.at("crown_top")).second,
              o.sizes.at("crown_radius"), 1e-12);
  // The narrowest ring anywhere is the waist.
  EXPECT_NEAR(radius_range(o.mesh, o.sizes.at("base_height"), o.sizes.at("crown_bottom")).first,
              waist, 1e-12);
}

TEST(Procedural, GobletStemAndBottleNeck) {
  const ProceduralObject goblet = make_procedural("goblet");
  const double stem = goblet.sizes.at("stem_radius");
  const double s0 = goblet.sizes.at("stem_bottom"), s1 = goblet.sizes.at("stem_top");
  const auto [lo, hi] = radius_range(goblet.mesh, s0 + 0.3 * (s1 - s0), s0 + 0.7 * (s1 - s0));
  EXPECT_NEAR(lo, stem, 1e-12);
  EXPECT_NEAR(hi, stem, 1e-12);
  EXPECT_GT(goblet.sizes.at("bowl_radius"), 2 * stem);
  EXPECT_GT(goblet.sizes.at("foot_radius"), 2 * stem);

  const ProceduralObject bottle = make_procedural("bottle");
  const double n0 = bottle.sizes.at("neck_bottom"), n1 = bottle.sizes.at("height");
  const auto [nlo, nhi] = radius_range(bottle.mesh, n0 + 0.2 * (n1 - n0), n0 + 0.6 * (n1 - n0));
  EXPECT_NEAR(nlo, bottle.sizes.at("neck_radius"), 1e-12);
  EXPECT_NEAR(nhi, bottle.sizes.at("neck_radius"), 1e-12);
}

TEST(Procedural, TableLegsAreFarApart) {
  const ProceduralObject o = make_procedural("table");
  const Box box = bounding_box(o.mesh);
  EXPECT_NEAR(box.size().x(), o.sizes.at("top_width"), 1e-12);
  EXPECT_NEAR(box.size().y(), o.sizes.at("top_depth"), 1e-12);
  EXPECT_GE(box.size().maxCoeff(), 0.3);
  EXPECT_LE(box.size().maxCoeff(), 0.6);
  EXPECT_GT(o.sizes.at("leg_gap_x"), 5 * o.sizes.at("leg_width"));
  EXPECT_GT(o.sizes.at("leg_gap_y"), 5 * o.sizes.at("leg_width"));
  // Exact boxes: the mesh volume equals the analytic one up to rounding.
  EXPECT_NEAR(signed_volume(o.mesh), o.analytic_volume, 1e-12);
  // Below the top, every vertex lies on the side or foot of one of four square legs at (+-sx/2,
  // +-sy/2).
  const double sx = o.sizes.at("leg_spacing_x"), sy = o.sizes.at("leg_spacing_y");
  const double half = o.sizes.at("leg_width") / 2;
  std::size_t below = 0, off_legs = 0;
  for (const auto& v : o.mesh.vertices) {
    if (v.z() >= o.sizes.at("leg_length")) continue;
    ++below;
    const double dx = std::abs(std::abs(v.x()) - sx / 2), dy = std::abs(std::abs(v.y()) - sy / 2);
    const bool on_side = (std::abs(dx - half) < 1e-12 && dy <= half + 1e-12) ||
                         (std::abs(dy - half) < 1e-12 && dx <= half + 1e-12);
    const bool on_foot = v.z() == 0 && dx <= half + 1e-12 && dy <= half + 1e-12;
    if (!on_side && !on_foot) ++off_legs;
  }
  EXPECT_GT(below, 16u);
  EXPECT_EQ(off_legs, 0u);
}

TEST(Procedural, MonitorColumnIsNarrow) {
  const ProceduralObject o = make_procedural("monitor", {{"column_x", 0.05}, {"column_y", -0.002}});
  EXPECT_TRUE(is_solid_surface(analyze_mesh(o.mesh)));
  EXPECT_NEAR(signed_volume(o.mesh), o.analytic_volume, 0.01 * o.analytic_volume);
  EXPECT_EQ(o.sizes.at("column_x"), 0.05);
  EXPECT_EQ(o.sizes.at("column_y"), -0.002);
  const double rc = o.sizes.at("column_radius");
  EXPECT_LT(4 * rc, o.sizes.at("base_depth"));
  EXPECT_LT(4 * rc, o.sizes.at("screen_width"));
  // Vertices between base and screen lie on the column.
  double worst = 0;
  for (const auto& v : o.mesh.vertices)
    if (v.z() > o.sizes.at("base_thickness") + 1e-9 && v.z() < o.sizes.at("screen_bottom") - 1e-9)
      worst = std::max(worst, std::abs(std::hypot(v.x() - 0.05, v.y() + 0.002) - rc));
  EXPECT_LT(worst, 1e-9);
}

TEST(Procedural, MugHandleMakesAHole) {
  const ProceduralObject o = make_procedural("mug");
  const Box box = bounding_box(o.mesh);
  EXPECT_NEAR(box.max.x(), o.sizes.at("handle_outer_x"), 1e-3);
  EXPECT_GT(o.sizes.at("handle_hole_radius"), o.sizes.at("handle_thickness"));
}

}  // namespace
}  // namespace cagebench
