// Distances to a surface for neck detection: the bounding volume hierarchy against CGAL's exact
// point-triangle distances, with and without hints, and SurfaceQueries against CGAL's AABB tree.

#include "cagebench/features/distance_field.hpp"
#include "cagebench/geometry/triangle_bvh.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/packaged.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/squared_distance_3.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace cagebench {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;

Point to_point(const Vec3& p) {
  return {p.x(), p.y(), p.z()};
}

Triangle triangle(const SurfaceMesh& s, int face) {
  const auto& f = s.faces[face];
  return {to_point(s.vertices[f[0]]), to_point(s.vertices[f[1]]), to_point(s.vertices[f[2]])};
}

// The squared distance from p to t by CGAL: the smaller of its point-triangle distance and the
// distances to the three edges (parts of the triangle, so never below the true distance), because
// the point-triangle distance is inaccurate on slivers and undefined on degenerate triangles.
double squared_distance(const Point& p, const Triangle& t) {
  double best = t.is_degenerate() ? CGAL::squared_distance(p, t[0]) : CGAL::squared_distance(p, t);
  for (int e = 0; e < 3; ++e) {
    const Kernel::Segment_3 s(t[e], t[(e + 1) % 3]);
    if (!s.is_degenerate()) best = std::min(best, CGAL::squared_distance(p, s));
  }
  return best;
}

// Random triangles in the unit cube, with degenerate ones mixed in: zero area (collinear
// corners), a repeated corner, and a single point.
SurfaceMesh triangle_soup(int count, std::mt19937& random) {
  std::uniform_real_distribution<double> unit(0, 1), small(-0.05, 0.05);
  SurfaceMesh s;
  for (int i = 0; i < count; ++i) {
    const Vec3 a(unit(random), unit(random), unit(random));
    const Vec3 b = a + Vec3(small(random), small(random), small(random));
    Vec3 c = a + Vec3(small(random), small(random), small(random));
    if (i % 17 == 3) c = a + 0.37 * (b - a);  // collinear
    if (i % 23 == 5) c = b;                   // repeated corner
    const int base = static_cast<int>(s.vertices.size());
    s.vertices.insert(s.vertices.end(), {a, i % 29 == 7 ? a : b, i % 29 == 7 ? a : c});
    s.faces.push_back({base, base + 1, base + 2});
  }
  return s;
}

TEST(TriangleBvh, NearestMatchesCgalOverEveryTriangle) {
  std::mt19937 random(7);
  const SurfaceMesh soup = triangle_soup(600, random);
  const TriangleBvh bvh(soup);
  ASSERT_EQ(bvh.triangle_count(), soup.faces.size());
  std::vector<Triangle> triangles;
  for (int f = 0; f < static_cast<int>(soup.faces.size()); ++f)
    triangles.push_back(triangle(soup, f));
  std::uniform_real_distribution<double> around(-0.3, 1.3);
  for (int i = 0; i < 400; ++i) {
    // Free points, and points on a triangle (distance 0).
    Vec3 q(around(random), around(random), around(random));
    if (i % 10 == 0) q = soup.vertices[soup.faces[i % soup.faces.size()][1]];
    double brute = std::numeric_limits<double>::infinity();
    for (const Triangle& t : triangles) brute = std::min(brute, squared_distance(to_point(q), t));
    const TriangleBvh::Nearest n = bvh.nearest(q);
    EXPECT_NEAR(n.squared_distance, brute, 1e-14 * (1 + brute)) << i;
    EXPECT_NEAR((n.point - q).squaredNorm(), n.squared_distance, 1e-15);
    // The point lies on the reported triangle.
    EXPECT_LT(squared_distance(to_point(n.point), triangles[n.triangle]), 1e-24) << i;
    // A hint changes only the work.
    const int hint = static_cast<int>(random() % soup.faces.size());
    EXPECT_NEAR(bvh.nearest(q, hint).squared_distance, n.squared_distance,
                1e-15 * (1 + n.squared_distance));
  }
}

TEST(TriangleBvh, SkewedTriangleSizesStayExact) {
  // Triangles halving in size and distance towards the origin: the split heuristic peels them
  // off one by one (a hierarchy as deep as there are triangles) until the depth cap switches to
  // median splits; queries stay exact.
  SurfaceMesh s;
  for (int i = 0; i < 300; ++i) {
    const double x = std::pow(0.5, i);
    const int base = static_cast<int>(s.vertices.size());
    s.vertices.insert(s.vertices.end(),
                      {Vec3(x, 0, 0), Vec3(x, 0.01 * x, 0), Vec3(x, 0, 0.01 * x)});
    s.faces.push_back({base, base + 1, base + 2});
  }
  const TriangleBvh bvh(s);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> around(-0.1, 1.1);
  for (int i = 0; i < 200; ++i) {
    const Vec3 q(around(random), around(random) * 0.02, around(random) * 0.02);
    double brute = std::numeric_limits<double>::infinity();
    for (int f = 0; f < static_cast<int>(s.faces.size()); ++f)
      brute = std::min(brute, squared_distance(to_point(q), triangle(s, f)));
    EXPECT_NEAR(bvh.nearest(q).squared_distance, brute, 1e-14 * (1 + brute)) << i;
  }
}

// The squared distance from the segment pq to t by CGAL: 0 when they meet (exact test), otherwise
// the least of the ends' distances to t and the segment's distances to its edges.
double squared_distance(const Point& p, const Point& q, const Triangle& t) {
  const Kernel::Segment_3 pq(p, q);
  if (!t.is_degenerate() && CGAL::do_intersect(pq, t)) return 0;
  double best = std::min(squared_distance(p, t), squared_distance(q, t));
  for (int e = 0; e < 3; ++e)
    best = std::min(best, CGAL::squared_distance(pq, Kernel::Segment_3(t[e], t[(e + 1) % 3])));
  return best;
}

TEST(TriangleBvh, SegmentDistanceMatchesCgalAndDenseSampling) {
  std::mt19937 random(13);
  const SurfaceMesh soup = triangle_soup(400, random);
  const TriangleBvh bvh(soup);
  std::vector<Triangle> triangles;
  for (int f = 0; f < static_cast<int>(soup.faces.size()); ++f)
    triangles.push_back(triangle(soup, f));
  std::uniform_real_distribution<double> around(-0.3, 1.3), step(-0.2, 0.2);
  int crossing = 0;
  for (int i = 0; i < 300; ++i) {
    // Short and long segments, points (a == b), and segments through a triangle's centroid.
    const Vec3 a(around(random), around(random), around(random));
    Vec3 b = i % 3 == 0 ? Vec3(around(random), around(random), around(random))
                        : Vec3(a + Vec3(step(random), step(random), step(random)));
    if (i % 25 == 0) b = a;
    if (i % 7 == 0) {
      const auto& f = soup.faces[i % soup.faces.size()];
      const Vec3 centroid = (soup.vertices[f[0]] + soup.vertices[f[1]] + soup.vertices[f[2]]) / 3;
      b = 2 * centroid - a;
    }
    double brute = std::numeric_limits<double>::infinity();
    for (const Triangle& t : triangles)
      brute = std::min(brute, squared_distance(to_point(a), to_point(b), t));
    crossing += brute == 0;
    const double d = bvh.segment_distance(a, b);
    EXPECT_NEAR(d * d, brute, 1e-14 * (1 + brute)) << i;
    // An upper bound changes only the work.
    EXPECT_NEAR(bvh.segment_distance(a, b, std::sqrt(brute) + 0.01), d, 1e-15) << i;
    // The distance is the least point distance along the segment: no sample comes nearer, and
    // every point lies within half a sample spacing of one.
    constexpr int kSamples = 400;
    double sampled = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= kSamples; ++k)
      sampled = std::min(
          sampled, std::sqrt(bvh.nearest(a + (b - a) * (double(k) / kSamples)).squared_distance));
    EXPECT_LE(d, sampled + 1e-12) << i;
    EXPECT_GE(d, sampled - 0.5 * (b - a).norm() / kSamples - 1e-12) << i;
  }
  EXPECT_GT(crossing, 20);  // the segments through centroids
  EXPECT_TRUE(std::isinf(TriangleBvh(SurfaceMesh{}).segment_distance(Vec3::Zero(), Vec3::Ones())));
}

TEST(TriangleBvh, EmptyAndTinySurfaces) {
  const TriangleBvh empty(SurfaceMesh{});
  EXPECT_EQ(empty.nearest(Vec3(0, 0, 0)).triangle, -1);
  EXPECT_TRUE(std::isinf(empty.nearest(Vec3(0, 0, 0)).squared_distance));
  const SurfaceMesh one{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, {{0, 1, 2}}};
  const TriangleBvh single(one);
  const TriangleBvh::Nearest above = single.nearest(Vec3(0.25, 0.25, 2));
  EXPECT_EQ(above.triangle, 0);
  EXPECT_DOUBLE_EQ(above.squared_distance, 4);
  EXPECT_DOUBLE_EQ(single.nearest(Vec3(2, 2, 0)).squared_distance, 4.5);  // nearest edge
  EXPECT_DOUBLE_EQ(single.nearest(Vec3(-1, -1, 0)).squared_distance, 2);  // nearest corner
}

TEST(SurfaceQueries, AgreesWithCgalAabbTreeOnTheBear) {
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  const SurfaceMesh bear = read_mesh(packaged_mesh("bear.off"));
  std::vector<Triangle> triangles;
  for (int f = 0; f < static_cast<int>(bear.faces.size()); ++f)
    triangles.push_back(triangle(bear, f));
  Tree tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();
  const SurfaceQueries distance(bear);
  const Box box = bounding_box(bear);
  std::mt19937 random(3);
  std::uniform_real_distribution<double> unit(-0.1, 1.1);
  std::vector<Vec3> points;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 t(unit(random), unit(random), unit(random));
    points.push_back(box.min + t.cwiseProduct(box.max - box.min));
  }
  const std::vector<double> many = distance.distances(points);
  int hint = -1;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double expected = std::sqrt(tree.squared_distance(to_point(points[i])));
    EXPECT_NEAR(distance.distance(points[i]), expected, 1e-12) << i;
    EXPECT_EQ(many[i], distance.distance(points[i]));
    const SurfaceQueries::Nearest n = distance.nearest(points[i], hint);
    EXPECT_NEAR(n.distance, expected, 1e-12) << i;
    EXPECT_NEAR((n.point - points[i]).norm(), n.distance, 1e-12);
    hint = n.triangle;
  }
}

}  // namespace
}  // namespace cagebench
