// Exact linking numbers: known links, orientation, invariance, agreement with the Gauss integral,
// and curves that meet.

#include "cagebench/geometry/linking.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using cagebench::Polyline;
using cagebench::Vec3;

Polyline circle(const Vec3& centre, const Vec3& e1, const Vec3& e2, double radius, int n) {
  Polyline c;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    c.push_back(centre + radius * (std::cos(t) * e1 + std::sin(t) * e2));
  }
  return c;
}

// The Hopf link: a unit circle in the xy-plane and one in the xz-plane through its centre.
std::pair<Polyline, Polyline> hopf(int n = 48) {
  return {circle(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 1, n),
          circle(Vec3(1, 0, 0), Vec3::UnitX(), Vec3::UnitZ(), 1, n)};
}

// The two components of the (2, 2q) torus link on the torus of radii 2 and 0.7: each winds once
// around the axis and q times around the tube, the second half a tube turn behind the first.
std::pair<Polyline, Polyline> torus_link(int q) {
  const int n = 64 * q;
  Polyline a, b;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    for (int k = 0; k < 2; ++k) {
      const double phi = -q * t + M_PI * k;
      const double r = 2 + 0.7 * std::cos(phi);
      (k ? b : a).push_back(Vec3(r * std::cos(t), r * std::sin(t), 0.7 * std::sin(phi)));
    }
  }
  return {a, b};
}

// The Whitehead link as its alternating five-crossing diagram: a figure eight x = sin t,
// y = sin t cos t whose heights make every crossing alternate, and a circle of radius 0.5 about
// its self-crossing.
std::pair<Polyline, Polyline> whitehead(int n = 200) {
  Polyline eight;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    eight.push_back(
        Vec3(std::sin(t), std::sin(t) * std::cos(t), 0.65 * std::cos(t) - 0.75 * std::cos(3 * t)));
  }
  return {circle(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 0.5, n), eight};
}

Polyline reversed(Polyline c) {
  std::reverse(c.begin(), c.end());
  return c;
}

// The Gauss integral of two closed polygons, each pair of segments integrated exactly (the
// solid-angle formula of Klenin and Langowski) and summed in floating point.
double gauss_segment_pairs(const Polyline& a, const Polyline& b) {
  double total = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      const Vec3 p1 = a[i], p2 = a[(i + 1) % a.size()], p3 = b[j], p4 = b[(j + 1) % b.size()];
      const Vec3 r13 = p3 - p1, r14 = p4 - p1, r23 = p3 - p2, r24 = p4 - p2;
      const Vec3 n1 = r13.cross(r14).normalized(), n2 = r14.cross(r24).normalized();
      const Vec3 n3 = r24.cross(r23).normalized(), n4 = r23.cross(r13).normalized();
      auto as = [](double x) { return std::asin(std::clamp(x, -1.0, 1.0)); };
      const double omega = as(n1.dot(n2)) + as(n2.dot(n3)) + as(n3.dot(n4)) + as(n4.dot(n1));
      const double s = ((p4 - p3).cross(p2 - p1)).dot(r13);
      total += (s > 0 ? omega : s < 0 ? -omega : 0.0);
    }
  return total / (4 * M_PI);
}

// The Gauss integral as written in the paper, by 8-point Gauss-Legendre quadrature on every pair
// of segments: 1/(4 pi) sum <(a(s) - b(t)) / |a(s) - b(t)|^3, a'(s) x b'(t)>.
double gauss_quadrature(const Polyline& a, const Polyline& b) {
  static const double x[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                              -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                              0.7966664774136267,  0.9602898564975363};
  static const double w[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                              0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                              0.2223810344533745, 0.1012285362903763};
  double total = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      const Vec3 a0 = a[i], da = a[(i + 1) % a.size()] - a0;
      const Vec3 b0 = b[j], db = b[(j + 1) % b.size()] - b0;
      for (int k = 0; k < 8; ++k)
        for (int l = 0; l < 8; ++l) {
          const Vec3 r = (a0 + 0.5 * (x[k] + 1) * da) - (b0 + 0.5 * (x[l] + 1) * db);
          total += 0.25 * w[k] * w[l] * r.dot(da.cross(db)) / std::pow(r.norm(), 3);
        }
    }
  return total / (4 * M_PI);
}

int lk(const Polyline& a, const Polyline& b) {
  const cagebench::LinkingResult r = cagebench::linking_number(a, b);
  EXPECT_FALSE(r.curves_intersect);
  return r.linking_number;
}

TEST(Linking, HopfLinkHasLinkingNumberOneWithTheSignOfTheGaussIntegral) {
  const auto [a, b] = hopf();
  const int value = lk(a, b);
  EXPECT_EQ(std::abs(value), 1);
  EXPECT_NEAR(gauss_quadrature(a, b), value, 1e-4);
  EXPECT_NEAR(gauss_segment_pairs(a, b), value, 1e-9);
}

TEST(Linking, ReversingOneCurveFlipsTheSignAndSwappingKeepsIt) {
  const auto [a, b] = hopf();
  EXPECT_EQ(lk(a, reversed(b)), -lk(a, b));
  EXPECT_EQ(lk(reversed(a), b), -lk(a, b));
  EXPECT_EQ(lk(b, a), lk(a, b));
  const auto [c, d] = torus_link(3);
  EXPECT_EQ(lk(c, reversed(d)), -lk(c, d));
}

TEST(Linking, TorusLinksT2_2qHaveLinkingNumberQ) {
  for (int q = 1; q <= 10; ++q) {
    const auto [a, b] = torus_link(q);
    EXPECT_EQ(lk(a, b), q) << "q = " << q;
    EXPECT_NEAR(gauss_segment_pairs(a, b), q, 1e-6) << "q = " << q;
  }
}

TEST(Linking, UnlinkedCirclesHaveLinkingNumberZero) {
  const Polyline a = circle(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 1, 40);
  EXPECT_EQ(lk(a, circle(Vec3(3, 0, 0), Vec3::UnitX(), Vec3::UnitZ(), 1, 40)), 0);   // apart
  EXPECT_EQ(lk(a, circle(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 0.5, 40)), 0);  // coplanar
  EXPECT_EQ(lk(a, circle(Vec3(0, 0, 1), Vec3::UnitX(), Vec3::UnitY(), 1, 40)), 0);   // stacked
}

TEST(Linking, WhiteheadLinkHasLinkingNumberZeroThoughItsDiagramCrosses) {
  const auto [a, b] = whitehead();
  const cagebench::LinkingResult r = cagebench::linking_number(a, b);
  EXPECT_FALSE(r.curves_intersect);
  EXPECT_EQ(r.linking_number, 0);
  EXPECT_GE(r.crossings, 4u);
  EXPECT_TRUE(cagebench::is_simple_closed(b));
}

TEST(Linking, UnchangedByAThousandSmallPerturbationsAndRigidMotions) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-5, 5);
  const auto [ha, hb] = hopf(32);
  const auto [ta, tb] = torus_link(2);
  const int hopf_lk = lk(ha, hb), torus_lk = lk(ta, tb);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(noise(rng), noise(rng), noise(rng), noise(rng)).normalized();
    const Vec3 shift(uniform(rng), uniform(rng), uniform(rng));
    auto move = [&](const Polyline& c) {
      Polyline out;
      for (const Vec3& p : c)
        out.push_back(q * p + shift + 0.01 * Vec3(noise(rng), noise(rng), noise(rng)));
      return out;
    };
    const bool torus = trial % 2;
    EXPECT_EQ(lk(move(torus ? ta : ha), move(torus ? tb : hb)), torus ? torus_lk : hopf_lk)
        << "trial " << trial;
  }
}

TEST(Linking, AgreesWithTheGaussIntegralOnRandomPolygons) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-1, 1);
  int nonzero = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Polyline a, b;
    const int n = 5 + trial % 20, m = 5 + (trial * 7) % 23;
    for (int i = 0; i < n; ++i) a.push_back(Vec3(uniform(rng), uniform(rng), uniform(rng)));
    for (int i = 0; i < m; ++i) b.push_back(Vec3(uniform(rng), uniform(rng), uniform(rng)));
    const cagebench::LinkingResult r = cagebench::linking_number(a, b);
    ASSERT_FALSE(r.curves_intersect);
    EXPECT_NEAR(gauss_segment_pairs(a, b), r.linking_number, 1e-6) << "trial " << trial;
    nonzero += r.linking_number != 0;
  }
  EXPECT_GT(nonzero, 20);  // the sample really contains linked pairs
}

TEST(Linking, CurvesThatTouchOrCrossAreReportedNeverCounted) {
  // Crossing inside two segments: a square's edge through (1, 0, 0) and a vertical segment.
  const Polyline square{{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  const Polyline through{{1, 0, -1}, {1, 0, 1}, {1, -3, 0}};
  EXPECT_TRUE(cagebench::linking_number(square, through).curves_intersect);
  // Touching at a shared vertex.
  const Polyline touching{{2, 2, 0}, {3, 3, 1}, {3, 2, 2}};
  EXPECT_TRUE(cagebench::linking_number(square, touching).curves_intersect);
  // A vertex lying on the other curve's edge.
  const Polyline on_edge{{1, 2, 0}, {1, 3, 1}, {1, 3, -1}};
  EXPECT_TRUE(cagebench::linking_number(square, on_edge).curves_intersect);
  // Overlapping collinear edges.
  const Polyline overlap{{0.5, 0, 0}, {1.5, 0, 0}, {1, -1, 1}};
  EXPECT_TRUE(cagebench::linking_number(square, overlap).curves_intersect);
  // Missing by 1e-12 still gives an integer: the vertical segment passes beside the edge.
  const Polyline near{{1, 1e-12, -1}, {1, 1e-12, 1}, {1, -3, 0}};
  const cagebench::LinkingResult r = cagebench::linking_number(square, near);
  EXPECT_FALSE(r.curves_intersect);
  EXPECT_EQ(std::abs(r.linking_number), 1);
  EXPECT_NEAR(gauss_segment_pairs(square, near), r.linking_number, 1e-6);
}

TEST(Linking, ADegenerateProjectionIsRejectedAndAnotherDirectionCounted) {
  // An edge of b runs exactly along the first projection direction tried, above a point of an
  // edge of a, so that it projects onto a's edge; b also pierces a once.
  const Vec3 w(0.2672612419124244, 0.5345224838248488, 0.8017837257372732);
  const Polyline a{{-5, 0, 0}, {5, 0, 0}, {0, 5, 0}};
  const Polyline b{2 * w, 4 * w, {1, 2, 5}, {1, 2, -5}, {0, -3, -3}};
  const cagebench::LinkingResult r = cagebench::linking_number(a, b);
  EXPECT_FALSE(r.curves_intersect);
  EXPECT_EQ(std::abs(r.linking_number), 1);
  EXPECT_NEAR(gauss_segment_pairs(a, b), r.linking_number, 1e-6);
  EXPECT_NE(r.direction, w);
}

TEST(Linking, SimplicityAndMeetingOfPolylines) {
  EXPECT_TRUE(cagebench::is_simple_closed(hopf().first));
  EXPECT_FALSE(
      cagebench::is_simple_closed({{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}));  // bow tie
  EXPECT_TRUE(cagebench::is_simple_path({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}));
  EXPECT_FALSE(cagebench::is_simple_path({{0, 0, 0}, {2, 0, 0}, {1, 0, 0}}));  // doubles back
  EXPECT_TRUE(cagebench::polylines_meet({{0, 0, 0}, {2, 0, 0}}, {{1, -1, 0}, {1, 1, 0}}));
  EXPECT_FALSE(cagebench::polylines_meet({{0, 0, 0}, {2, 0, 0}}, {{1, -1, 1e-9}, {1, 1, 1e-9}}));
}

}  // namespace
