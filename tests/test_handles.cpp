// Handle and tunnel loops of procedural objects against their analytic sizes, the interior loops
// h, and the linking certificate through a handle (docs/conditions.md, "Handles").

#include "cagebench/base/error.hpp"
#include "cagebench/certificate/certificate.hpp"
#include "cagebench/features/handles.hpp"
#include "cagebench/geometry/linking.hpp"
#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/mesh/procedural.hpp"
#include "cagebench/mesh/scan_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cagebench {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<const SurfaceHomologyLoop*> loops_of(const HandleAnalysis& a, SurfaceLoopKind kind) {
  std::vector<const SurfaceHomologyLoop*> out;
  for (const SurfaceHomologyLoop& l : a.loops)
    if (l.kind == kind) out.push_back(&l);
  return out;
}

double diagonal(const SurfaceMesh& mesh) {
  Box box{mesh.vertices.front(), mesh.vertices.front()};
  for (const Vec3& p : mesh.vertices) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box.diagonal();
}

// A circle of `radius` about `centre` in the plane spanned by unit vectors e1, e2.
Polyline circle(const Vec3& centre, const Vec3& e1, const Vec3& e2, double radius, int n = 96) {
  Polyline points;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n;
    points.push_back(centre + radius * (std::cos(t) * e1 + std::sin(t) * e2));
  }
  return points;
}

Loop closed_loop(Polyline points) {
  points.push_back(points.front());
  return Loop{{points}};
}

// Every interior loop is checked inside, clear of the surface by `min_clearance`, and goes around
// the material: it links the outer pushoff of a handle loop once.
void expect_usable_interior_loops(const HandleAnalysis& a, double min_clearance) {
  for (const InteriorLoop& h : a.interior) {
    EXPECT_TRUE(h.inside);
    EXPECT_GT(h.clearance, min_clearance);
    EXPECT_EQ(std::abs(h.lk_handle_loop), 1);
  }
}

TEST(Handles, TorusHasGenusOneAndLoopsOfTheAnalyticLengths) {
  const ProceduralObject torus = make_procedural("torus");
  const double R = torus.sizes.at("major_radius"), r = torus.sizes.at("minor_radius");
  const HandleAnalysis a = find_handles(torus.mesh);
  EXPECT_EQ(a.genus, 1);
  EXPECT_EQ(a.components, 1);
  EXPECT_EQ(a.spurious_loops, 0u);
  ASSERT_EQ(loops_of(a, SurfaceLoopKind::kHandle).size(), 1u);
  ASSERT_EQ(loops_of(a, SurfaceLoopKind::kTunnel).size(), 1u);
  // Around the tube, 2 pi r; around the hole, the inner equator 2 pi (R - r).
  EXPECT_NEAR(loops_of(a, SurfaceLoopKind::kHandle)[0]->length, 2 * kPi * r, 0.05 * 2 * kPi * r);
  EXPECT_NEAR(loops_of(a, SurfaceLoopKind::kTunnel)[0]->length, 2 * kPi * (R - r),
              0.05 * 2 * kPi * (R - r));
  ASSERT_EQ(a.interior.size(), 1u);
  expect_usable_interior_loops(a, 0.5 * r);
}

TEST(Handles, MugHasOneHandleAroundItsTube) {
  const ProceduralObject mug = make_procedural("mug");
  const double a_tube = mug.sizes.at("handle_thickness") / 2;
  const HandleAnalysis a = find_handles(mug.mesh);
  EXPECT_EQ(a.genus, 1);
  ASSERT_EQ(loops_of(a, SurfaceLoopKind::kHandle).size(), 1u);
  ASSERT_EQ(loops_of(a, SurfaceLoopKind::kTunnel).size(), 1u);
  EXPECT_NEAR(loops_of(a, SurfaceLoopKind::kHandle)[0]->length, 2 * kPi * a_tube,
              0.05 * 2 * kPi * a_tube);
  // Around the hole: longer than the hole's inner half-circle, shorter than its full circle
  // plus the wall's chord.
  const double hole = mug.sizes.at("handle_hole_radius");
  const double tunnel = loops_of(a, SurfaceLoopKind::kTunnel)[0]->length;
  EXPECT_GT(tunnel, kPi * hole);
  EXPECT_LT(tunnel, 2 * kPi * hole + 2 * hole);
  ASSERT_EQ(a.interior.size(), 1u);
  expect_usable_interior_loops(a, 0.25 * a_tube);
}

TEST(Handles, TwoRingsHaveGenusTwoAndTwoTubeLoops) {
  const ProceduralObject rings = make_procedural("two_rings");
  const double r = rings.sizes.at("minor_radius");
  const HandleAnalysis a = find_handles(rings.mesh);
  EXPECT_EQ(a.genus, 2);
  const auto handles = loops_of(a, SurfaceLoopKind::kHandle);
  ASSERT_EQ(handles.size(), 2u);
  for (const SurfaceHomologyLoop* l : handles)
    EXPECT_NEAR(l->length, 2 * kPi * r, 0.05 * 2 * kPi * r);
  EXPECT_EQ(loops_of(a, SurfaceLoopKind::kTunnel).size(), 2u);
  ASSERT_EQ(a.interior.size(), 2u);
  expect_usable_interior_loops(a, 0.25 * r);
  // The two interior loops go around different holes: on opposite sides of x = 0.
  double x0 = 0, x1 = 0;
  for (const Vec3& p : a.interior[0].points) x0 += p.x();
  for (const Vec3& p : a.interior[1].points) x1 += p.x();
  EXPECT_LT(x0 * x1, 0);
}

TEST(Handles, NoisyTwentyThousandFaceMugHasExactlyOneHandle) {
  const SurfaceMesh clean = make_procedural("mug", {}, 70).mesh;
  ASSERT_GT(clean.faces.size(), 18000u);
  ASSERT_LT(clean.faces.size(), 22000u);
  const SurfaceMesh noisy = with_scan_noise(clean, 0.003 * diagonal(clean), 7);
  const HandleAnalysis a = find_handles(noisy);
  EXPECT_EQ(a.genus, 1);
  EXPECT_EQ(a.spurious_loops, 0u);
  EXPECT_NEAR(a.min_tunnel_size, kDefaultMinTunnelFraction * diagonal(noisy), 1e-12);
  EXPECT_EQ(loops_of(a, SurfaceLoopKind::kHandle).size(), 1u);
  EXPECT_EQ(loops_of(a, SurfaceLoopKind::kTunnel).size(), 1u);
  ASSERT_EQ(a.interior.size(), 1u);
  EXPECT_TRUE(a.interior[0].inside);
}

TEST(Handles, AMinimumTunnelSizeLeavesShortLoopsOut) {
  const ProceduralObject torus = make_procedural("torus");
  HandleOptions options;
  options.min_tunnel_size = 0.2;  // above 2 pi r = 0.126, below 2 pi (R - r) = 0.377
  const HandleAnalysis a = find_handles(torus.mesh, options);
  EXPECT_EQ(a.genus, 1);
  EXPECT_EQ(a.spurious_loops, 1u);
  ASSERT_EQ(a.loops.size(), 1u);
  EXPECT_EQ(a.loops[0].kind, SurfaceLoopKind::kTunnel);
}

TEST(Handles, SphereLikeObjectsHaveNone) {
  const HandleAnalysis a = find_handles(make_procedural("dumbbell").mesh);
  EXPECT_EQ(a.genus, 0);
  EXPECT_TRUE(a.loops.empty());
  EXPECT_TRUE(a.interior.empty());
}

TEST(Handles, RefusesASurfaceWithABoundary) {
  SurfaceMesh open = make_procedural("torus").mesh;
  open.faces.pop_back();
  EXPECT_THROW(find_handles(open), InputError);
}

TEST(Handles, IsDeterministic) {
  const SurfaceMesh mesh = make_procedural("two_rings").mesh;
  const HandleAnalysis a = find_handles(mesh), b = find_handles(mesh);
  ASSERT_EQ(a.loops.size(), b.loops.size());
  for (std::size_t i = 0; i < a.loops.size(); ++i)
    EXPECT_EQ(a.loops[i].vertices, b.loops[i].vertices);
  ASSERT_EQ(a.interior.size(), b.interior.size());
  for (std::size_t i = 0; i < a.interior.size(); ++i)
    EXPECT_EQ(a.interior[i].points, b.interior[i].points);
}

// The household mug (hole 2.4 cm across) and a tool loop around its handle's tube at the point
// farthest from the body, through the hole.
class HandleCertificate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mug_ = new ProceduralObject(
        make_procedural("mug", {{"handle_radius", 0.016}, {"handle_thickness", 0.008}}));
    analysis_ = new HandleAnalysis(find_handles(mug_->mesh));
  }
  static void TearDownTestSuite() {
    delete mug_;
    delete analysis_;
  }
  // The tube's centre circle's point farthest from the body; the tube runs along z there.
  static Vec3 far_point() {
    const double c = mug_->sizes.at("handle_outer_x") - mug_->sizes.at("handle_thickness") / 2;
    return Vec3(c, 0, mug_->sizes.at("handle_z"));
  }
  static double tube() { return mug_->sizes.at("handle_thickness") / 2; }
  static const Polyline& h() { return analysis_->interior.at(0).points; }

  static ProceduralObject* mug_;
  static HandleAnalysis* analysis_;
};
ProceduralObject* HandleCertificate::mug_ = nullptr;
HandleAnalysis* HandleCertificate::analysis_ = nullptr;

TEST_F(HandleCertificate, TheHouseholdHoleIsTwoToThreeCentimetresAcross) {
  const double hole = 2 * mug_->sizes.at("handle_hole_radius");
  EXPECT_GE(hole, 0.02);
  EXPECT_LE(hole, 0.03);
  ASSERT_EQ(analysis_->interior.size(), 1u);
  EXPECT_TRUE(analysis_->interior[0].inside);
}

TEST_F(HandleCertificate, ALoopThroughTheHoleIsCaged) {
  const Loop l = closed_loop(circle(far_point(), Vec3::UnitX(), Vec3::UnitY(), tube() + 0.003));
  const Certificate c = verify_handle(mug_->mesh, l, h());
  EXPECT_EQ(c.verdict, Verdict::kCaged);
  EXPECT_TRUE(c.reasons.empty());
  EXPECT_TRUE(c.is_handle());
  EXPECT_EQ(c.theorem.kind, TheoremKind::kHandleLinking);
  EXPECT_FALSE(c.theorem.gap_reach);
  EXPECT_EQ(std::abs(c.handle.lk), 1);
  EXPECT_TRUE(c.handle.inside_object);
  EXPECT_NEAR(c.clearance, 0.003, 3e-4);  // the circle is 3 mm off the tube
  EXPECT_FALSE(c.penetrates);
  EXPECT_GT(c.epsilon, 0);
}

TEST_F(HandleCertificate, TheSameLoopBesideTheHandleIsUndecided) {
  const Loop l = closed_loop(
      circle(far_point() + Vec3(0, 0.02, 0), Vec3::UnitX(), Vec3::UnitY(), tube() + 0.003));
  const Certificate c = verify_handle(mug_->mesh, l, h());
  EXPECT_EQ(c.verdict, Verdict::kUndecided);
  EXPECT_EQ(c.handle.lk, 0);
  EXPECT_FALSE(c.penetrates);  // clear of the object, yet not through the hole
  ASSERT_EQ(c.reasons.size(), 1u);
  EXPECT_NE(c.reasons[0].find("lk(l, h) = 0"), std::string::npos);
}

TEST_F(HandleCertificate, ALoopInsideTheMaterialIsUndecided) {
  const Loop l = closed_loop(circle(far_point(), Vec3::UnitX(), Vec3::UnitY(), 0.5 * tube()));
  const Certificate c = verify_handle(mug_->mesh, l, h());
  EXPECT_EQ(c.verdict, Verdict::kUndecided);
  EXPECT_TRUE(c.penetrates);
}

TEST_F(HandleCertificate, AnInteriorLoopOutsideTheObjectIsRefused) {
  const Polyline outside = circle(far_point(), Vec3::UnitX(), Vec3::UnitY(), tube() + 0.001);
  const Loop l = closed_loop(circle(far_point(), Vec3::UnitX(), Vec3::UnitY(), tube() + 0.003));
  const Certificate c = verify_handle(mug_->mesh, l, outside);
  EXPECT_EQ(c.verdict, Verdict::kUndecided);
  EXPECT_FALSE(c.handle.inside_object);
}

TEST_F(HandleCertificate, GapsAreHeldToTheInteriorLoopsClearance) {
  // Two arcs of the circle with gaps between them: a short gap is closer than epsilon_h to the
  // arcs everywhere; a gap of half the circle is not.
  const Polyline full = circle(far_point(), Vec3::UnitX(), Vec3::UnitY(), tube() + 0.003, 96);
  const auto arcs = [&](int skip) {
    Loop l;
    l.tools.push_back(Polyline(full.begin(), full.begin() + 48 - skip));
    l.tools.push_back(Polyline(full.begin() + 48, full.end() - skip));
    return l;
  };
  const Certificate short_gap = verify_handle(mug_->mesh, arcs(1), h());
  EXPECT_EQ(short_gap.verdict, Verdict::kCaged);
  EXPECT_TRUE(short_gap.theorem.gap_reach);
  EXPECT_LT(short_gap.gap_reach, short_gap.epsilon);
  const Certificate long_gap = verify_handle(mug_->mesh, arcs(40), h());
  EXPECT_EQ(long_gap.verdict, Verdict::kUndecided);
  EXPECT_GE(long_gap.gap_reach, long_gap.epsilon);
}

TEST(HandleCertificateInput, RefusesDegenerateInput) {
  const SurfaceMesh torus = make_procedural("torus").mesh;
  const Loop l = closed_loop(circle(Vec3(0.08, 0, 0.02), Vec3::UnitX(), Vec3::UnitZ(), 0.03));
  EXPECT_THROW(verify_handle(torus, l, Polyline{Vec3::Zero(), Vec3::UnitX()}), InputError);
  EXPECT_THROW(verify_handle(torus, Loop{}, Polyline(3, Vec3::Zero())), InputError);
}

TEST(HandleCertificateInput, TorusCoreLinksALoopAroundTheTube) {
  // The torus stands on z = 0: its tube's centre circle has radius 0.08 at height 0.02.
  const SurfaceMesh torus = make_procedural("torus").mesh;
  const Polyline core = circle(Vec3(0, 0, 0.02), Vec3::UnitX(), Vec3::UnitY(), 0.08);
  const Loop around = closed_loop(circle(Vec3(0.08, 0, 0.02), Vec3::UnitX(), Vec3::UnitZ(), 0.03));
  const Certificate c = verify_handle(torus, around, core);
  EXPECT_EQ(c.verdict, Verdict::kCaged);
  EXPECT_EQ(std::abs(c.handle.lk), 1);
  EXPECT_NEAR(c.epsilon, 0.02, 1e-3);
}

}  // namespace
}  // namespace cagebench
