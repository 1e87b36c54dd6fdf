#include "cagebench/mesh/procedural.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/base/number_range.hpp"
#include "cagebench/geometry/cgal_bridge.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <tuple>

namespace cagebench {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kDefaultResolution = 64;

using Vec2 = Eigen::Vector2d;  // (r, z): distance from the z axis, height

// ---------------------------------------------------------------------------------------------
// Profiles of solids of revolution: a chain of straight pieces and circular arcs in the (r, z)
// half-plane. An open profile runs from a pole on the axis to a pole on the axis; a closed one is
// a loop off the axis. Either is traversed counter-clockwise around the region it bounds, so the
// revolved surface faces outward.

struct ProfileSegment {
  bool arc = false;
  Vec2 start = Vec2::Zero(), end = Vec2::Zero();  // end points
  Vec2 center = Vec2::Zero();                     // arc centre
  double radius = 0;                              // arc radius
  double angle0 = 0;  // arc from angle0 to angle1 (counter-clockwise when angle1 > angle0)
  double angle1 = 0;
};

ProfileSegment line_segment(const Vec2& a, const Vec2& b) {
  ProfileSegment s;
  s.start = a;
  s.end = b;
  return s;
}

ProfileSegment arc_segment(const Vec2& center, double radius, double angle0, double angle1) {
  ProfileSegment s;
  s.arc = true;
  s.center = center;
  s.radius = radius;
  s.angle0 = angle0;
  s.angle1 = angle1;
  s.start = center + radius * Vec2(std::cos(angle0), std::sin(angle0));
  s.end = center + radius * Vec2(std::cos(angle1), std::sin(angle1));
  return s;
}

// Antiderivative of pi r^2 dz along an arc, in the arc angle t.
double arc_volume_antiderivative(const ProfileSegment& s, double t) {
  const double c = s.center.x(), rho = s.radius, sn = std::sin(t);
  return c * c * sn + 2 * c * rho * (t / 2 + std::sin(2 * t) / 4) +
         rho * rho * (sn - sn * sn * sn / 3);
}

// Exact integral of pi r^2 dz along the segment; summed over a counter-clockwise profile it is
// the volume of the solid of revolution (Green's theorem).
double segment_volume(const ProfileSegment& s) {
  if (s.arc)
    return kPi * s.radius *
           (arc_volume_antiderivative(s, s.angle1) - arc_volume_antiderivative(s, s.angle0));
  const double r0 = s.start.x(), r1 = s.end.x();
  return kPi * (s.end.y() - s.start.y()) * (r0 * r0 + r0 * r1 + r1 * r1) / 3;
}

double profile_volume(const std::vector<ProfileSegment>& profile) {
  double volume = 0;
  for (const auto& s : profile) volume += segment_volume(s);
  return volume;
}

// Samples the profile: arcs in steps of at most `max_angle`, lines in steps of at most
// `max_length`. Each segment contributes its points without its end point; the end point of the
// last segment is appended for an open profile.
std::vector<Vec2> sample_profile(const std::vector<ProfileSegment>& profile, bool closed,
                                 double max_angle, double max_length) {
  std::vector<Vec2> points;
  for (const auto& s : profile) {
    if (s.arc) {
      const double sweep = s.angle1 - s.angle0;
      // Small arcs (roundings of edges) need no finer steps than the lines around them.
      const double by_angle = std::ceil(std::abs(sweep) / max_angle - 1e-9);
      const double by_length = std::ceil(4 * std::abs(sweep) * s.radius / max_length - 1e-9);
      const int pieces = std::max(2, static_cast<int>(std::min(by_angle, by_length)));
      for (int k = 0; k < pieces; ++k) {
        const double t = s.angle0 + sweep * k / pieces;
        points.push_back(s.center + s.radius * Vec2(std::cos(t), std::sin(t)));
      }
    } else {
      const double length = (s.end - s.start).norm();
      const int pieces = std::max(1, static_cast<int>(std::ceil(length / max_length - 1e-9)));
      for (int k = 0; k < pieces; ++k) points.push_back(s.start + (s.end - s.start) * k / pieces);
    }
  }
  if (!closed) points.push_back(profile.back().end);
  return points;
}

double cross2(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a);
  const double d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
  return ((d1 > 0) != (d2 > 0) || d1 == 0 || d2 == 0) &&
         ((d3 > 0) != (d4 > 0) || d3 == 0 || d4 == 0) &&
         std::min(a.x(), b.x()) <= std::max(c.x(), d.x()) &&
         std::min(c.x(), d.x()) <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= std::max(c.y(), d.y()) &&
         std::min(c.y(), d.y()) <= std::max(a.y(), b.y());
}

// Throws InputError unless the sampled profile is a simple curve off the axis (poles excepted).
void require_simple_profile(const std::vector<Vec2>& points, bool closed,
                            const std::string& recipe) {
  const std::size_t n = points.size();
  const std::size_t first = closed ? 0 : 1, last = closed ? n : n - 1;
  for (std::size_t i = first; i < last; ++i)
    if (!(points[i].x() > 0))
      throw InputError(recipe + ": the parameters put part of the profile on or across the axis");
  const std::size_t edges = closed ? n : n - 1;
  for (std::size_t i = 0; i < edges; ++i)
    for (std::size_t j = i + 2; j < edges; ++j) {
      if (closed && i == 0 && j == edges - 1) continue;
      if (segments_cross(points[i], points[(i + 1) % n], points[j], points[(j + 1) % n]))
        throw InputError(recipe + ": the parameters give a self-intersecting profile");
    }
}

// A polygonal profile with rounded corners: corners[i] is rounded with an arc of radius
// fillet[i] tangent to both neighbouring edges (0 keeps the corner sharp). Radii are reduced
// where two roundings would not fit on one edge. The first and last points are poles.
std::vector<ProfileSegment> filleted_profile(const std::vector<Vec2>& corners,
                                             const std::vector<double>& fillet) {
  const std::size_t n = corners.size();
  std::vector<double> turn(n, 0), tangent(n, 0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec2 u = (corners[i] - corners[i - 1]).normalized();
    const Vec2 w = (corners[i + 1] - corners[i]).normalized();
    turn[i] = std::atan2(cross2(u, w), u.dot(w));
    tangent[i] = fillet[i] * std::tan(std::abs(turn[i]) / 2);
  }
  std::vector<double> scale(n, 1.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double length = (corners[i + 1] - corners[i]).norm();
    const double used = tangent[i] + tangent[i + 1];
    if (used > 0.98 * length) {
      const double f = 0.98 * length / used;
      scale[i] = std::min(scale[i], f);
      scale[i + 1] = std::min(scale[i + 1], f);
    }
  }
  std::vector<ProfileSegment> profile;
  Vec2 cursor = corners[0];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double t = tangent[i] * scale[i];
    if (t <= 0 || std::abs(turn[i]) < 1e-12) {  // a sharp corner
      profile.push_back(line_segment(cursor, corners[i]));
      cursor = corners[i];
      continue;
    }
    const double radius = t / std::tan(std::abs(turn[i]) / 2);
    const Vec2 u = (corners[i] - corners[i - 1]).normalized();
    const Vec2 w = (corners[i + 1] - corners[i]).normalized();
    const Vec2 t1 = corners[i] - u * t, t2 = corners[i] + w * t;
    const Vec2 left(-u.y(), u.x());
    const Vec2 center = t1 + (turn[i] > 0 ? radius : -radius) * left;
    const double a0 = std::atan2(t1.y() - center.y(), t1.x() - center.x());
    profile.push_back(line_segment(cursor, t1));
    profile.push_back(arc_segment(center, radius, a0, a0 + turn[i]));
    profile.back().end = t2;
    cursor = t2;
  }
  profile.push_back(line_segment(cursor, corners[n - 1]));
  return profile;
}

// Revolves sampled profile points about the z axis with `segments` vertices per ring. An open
// profile's first and last points (on the axis) become single pole vertices.
SurfaceMesh revolve(const std::vector<Vec2>& points, bool closed, int segments) {
  SurfaceMesh mesh;
  std::vector<double> cosines(segments), sines(segments);
  for (int j = 0; j < segments; ++j) {
    const double angle = 2 * kPi * j / segments;
    cosines[j] = std::cos(angle);
    sines[j] = std::sin(angle);
  }
  const int n = static_cast<int>(points.size());
  std::vector<int> ring_start(n, -1);  // first vertex of ring i; a pole is one vertex
  for (int i = 0; i < n; ++i) {
    const Vec2& p = points[i];
    ring_start[i] = static_cast<int>(mesh.vertices.size());
    const bool pole = !closed && (i == 0 || i == n - 1);
    if (pole) {
      mesh.vertices.emplace_back(0.0, 0.0, p.y());
    } else {
      for (int j = 0; j < segments; ++j)
        mesh.vertices.emplace_back(p.x() * cosines[j], p.x() * sines[j], p.y());
    }
  }
  auto vertex = [&](int i, int j) {
    const bool pole = !closed && (i == 0 || i == n - 1);
    return pole ? ring_start[i] : ring_start[i] + (j % segments);
  };
  const int strips = closed ? n : n - 1;
  for (int i = 0; i < strips; ++i) {
    const int next = (i + 1) % n;
    const bool lower_pole = !closed && i == 0;
    const bool upper_pole = !closed && next == n - 1;
    for (int j = 0; j < segments; ++j) {
      const int a = vertex(i, j), b = vertex(i, j + 1), c = vertex(next, j + 1),
                d = vertex(next, j);
      if (!lower_pole) mesh.faces.push_back({a, b, c});
      if (!upper_pole) mesh.faces.push_back({a, c, d});
    }
  }
  return mesh;
}

// The surface of revolution of `profile`, sampled for `segments` around a full turn; straight
// pieces are split into steps of at most `max_length` (0: the ring spacing at the widest radius).
SurfaceMesh revolve_profile(const std::vector<ProfileSegment>& profile, bool closed, int segments,
                            const std::string& recipe, double max_length = 0) {
  double max_radius = 0;
  for (const auto& s : profile)
    max_radius =
        std::max({max_radius, s.start.x(), s.end.x(), s.arc ? s.center.x() + s.radius : 0.0});
  const double max_angle = 2 * kPi / segments;
  if (max_length <= 0) max_length = 2 * kPi * max_radius / segments;
  const std::vector<Vec2> points = sample_profile(profile, closed, max_angle, max_length);
  require_simple_profile(points, closed, recipe);
  return revolve(points, closed, segments);
}

void transform(SurfaceMesh& mesh, const Eigen::Matrix3d& rotation, const Vec3& translation) {
  for (auto& v : mesh.vertices) v = rotation * v + translation;
}

// A box [lo, hi] with every face split into a grid of cells no longer than `max_cell`.
SurfaceMesh grid_box(const Vec3& lo, const Vec3& hi, double max_cell) {
  int cells[3];
  for (int a = 0; a < 3; ++a)
    cells[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / max_cell - 1e-9)));
  SurfaceMesh mesh;
  std::map<std::array<int, 3>, int> index;
  auto vertex = [&](const std::array<int, 3>& g) {
    auto [it, inserted] = index.try_emplace(g, static_cast<int>(mesh.vertices.size()));
    if (inserted) {
      Vec3 p;
      for (int a = 0; a < 3; ++a)
        p[a] = g[a] == cells[a] ? hi[a] : lo[a] + (hi[a] - lo[a]) * g[a] / cells[a];
      mesh.vertices.push_back(p);
    }
    return it->second;
  };
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;  // e_b x e_c = e_a
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < cells[b]; ++i)
        for (int j = 0; j < cells[c]; ++j) {
          std::array<int, 3> g00{}, g10{}, g11{}, g01{};
          for (auto* g : {&g00, &g10, &g11, &g01}) (*g)[a] = side ? cells[a] : 0;
          g00[b] = i, g00[c] = j;
          g10[b] = i + 1, g10[c] = j;
          g11[b] = i + 1, g11[c] = j + 1;
          g01[b] = i, g01[c] = j + 1;
          const int v00 = vertex(g00), v10 = vertex(g10), v11 = vertex(g11), v01 = vertex(g01);
          if (side) {
            mesh.faces.push_back({v00, v10, v11});
            mesh.faces.push_back({v00, v11, v01});
          } else {
            mesh.faces.push_back({v00, v11, v10});
            mesh.faces.push_back({v00, v01, v11});
          }
        }
    }
  }
  return mesh;
}

// A vertical cylinder with its axis at (x, y), from z0 to z1, split along its length into steps
// of at most max_length.
SurfaceMesh cylinder(double x, double y, double radius, double z0, double z1, int segments,
                     double max_length) {
  const std::vector<ProfileSegment> profile{line_segment({0, z0}, {radius, z0}),
                                            line_segment({radius, z0}, {radius, z1}),
                                            line_segment({radius, z1}, {0, z1})};
  SurfaceMesh mesh = revolve_profile(profile, false, segments, "cylinder", max_length);
  transform(mesh, Eigen::Matrix3d::Identity(), Vec3(x, y, 0));
  return mesh;
}

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;

// The mesh with its vertices sorted by position and its faces sorted (each starting at its
// smallest index, orientation kept): the same surface always comes out in the same order.
SurfaceMesh canonical_order(const SurfaceMesh& mesh) {
  std::vector<int> order(mesh.vertices.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  auto key = [&](int i) {
    const Vec3& v = mesh.vertices[i];
    return std::make_tuple(v.z(), v.y(), v.x());
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  std::vector<int> new_index(order.size());
  SurfaceMesh out;
  for (std::size_t i = 0; i < order.size(); ++i) {
    new_index[order[i]] = static_cast<int>(i);
    out.vertices.push_back(mesh.vertices[order[i]]);
  }
  for (const auto& f : mesh.faces) {
    std::array<int, 3> g{new_index[f[0]], new_index[f[1]], new_index[f[2]]};
    std::rotate(g.begin(), std::min_element(g.begin(), g.end()), g.end());
    out.faces.push_back(g);
  }
  std::sort(out.faces.begin(), out.faces.end());
  return out;
}

// The union of closed, outward, non-self-intersecting parts as one surface (CGAL corefinement).
SurfaceMesh mesh_union(const std::vector<SurfaceMesh>& parts) {
  CgalMesh result = to_cgal<CgalMesh>(parts.at(0));
  for (std::size_t i = 1; i < parts.size(); ++i) {
    CgalMesh part = to_cgal<CgalMesh>(parts[i]);
    CgalMesh merged;
    if (!CGAL::Polygon_mesh_processing::corefine_and_compute_union(result, part, merged))
      throw std::logic_error("procedural union failed");
    result = std::move(merged);
  }
  return canonical_order(from_cgal(result, "procedural union"));
}

// ---------------------------------------------------------------------------------------------
// Recipes.

using Params = std::map<std::string, double>;

struct Recipe {
  std::string name;
  std::vector<std::pair<std::string, double>> defaults;
  std::function<void(const Params&, int, ProceduralObject&)> build;
};

void require_less(const Params& p, const std::string& recipe, const std::string& small,
                  const std::string& large) {
  if (!(p.at(small) < p.at(large)))
    throw InputError(recipe + ": " + small + " must be smaller than " + large + " (" + small +
                     " = " + number_text(p.at(small)) + ", " + large + " = " +
                     number_text(p.at(large)) + ")");
}

void require_condition(bool ok, const std::string& recipe, const std::string& what) {
  if (!ok) throw InputError(recipe + ": " + what);
}

void build_dumbbell(const Params& p, int segments, ProceduralObject& o) {
  require_less(p, "dumbbell", "r", "R");
  const double R = p.at("R"), r = p.at("r"), L = p.at("L");
  const double centers = 2 * R + L;
  const double join = std::acos(r / R);  // arc angle where the ball meets the bar
  const std::vector<ProfileSegment> profile{
      arc_segment({0, R}, R, -kPi / 2, join),
      line_segment({r, R + R * std::sin(join)}, {r, R + centers - R * std::sin(join)}),
      arc_segment({0, R + centers}, R, -join, kPi / 2)};
  o.mesh = revolve_profile(profile, false, segments, "dumbbell");
  o.analytic_volume = profile_volume(profile);
  o.sizes = {{"neck_radius", r},
             {"wide_radius", R},
             {"bar_length", L},
             {"neck_length", centers - 2 * R * std::sin(join)},
             {"height", 2 * R + centers}};
}

void build_torus(const Params& p, int segments, ProceduralObject& o) {
  require_less(p, "torus", "minor_radius", "major_radius");
  const double a = p.at("minor_radius"), R = p.at("major_radius");
  const std::vector<ProfileSegment> profile{arc_segment({R, a}, a, -kPi, kPi)};
  o.mesh = revolve_profile(profile, true, segments, "torus");
  o.analytic_volume = profile_volume(profile);
  o.sizes = {{"major_radius", R},    {"minor_radius", a},     {"neck_radius", a},
             {"hole_radius", R - a}, {"outer_radius", R + a}, {"height", 2 * a}};
}

void build_bottle(const Params& p, int segments, ProceduralObject& o) {
  require_less(p, "bottle", "neck_radius", "body_radius");
  const double rb = p.at("body_radius"), hb = p.at("body_height"), rn = p.at("neck_radius");
  const double sh = p.at("shoulder_height"), nl = p.at("neck_length");
  const double height = hb + sh + nl;
  const std::vector<Vec2> corners{{0, 0},        {rb, 0},      {rb, hb},
                                  {rn, hb + sh}, {rn, height}, {0, height}};
  const std::vector<double> fillets{0, 0.2 * rb, 0.9 * rb, 0.3 * sh, 0.3 * rn, 0};
  const auto profile = filleted_profile(corners, fillets);
  o.mesh = revolve_profile(profile, false, segments, "bottle");
  o.analytic_volume = profile_volume(profile);
  o.sizes = {{"neck_radius", rn}, {"wide_radius", rb},      {"body_radius", rb},
             {"neck_length", nl}, {"neck_bottom", hb + sh}, {"height", height}};
}

void build_queen(const Params& p, int segments, ProceduralObject& o) {
  require_less(p, "queen", "waist_radius", "base_radius");
  require_less(p, "queen", "waist_radius", "crown_radius");
  require_less(p, "queen", "base_height", "waist_bottom");
  require_less(p, "queen", "waist_bottom", "waist_top");
  require_less(p, "queen", "waist_top", "crown_bottom");
  require_less(p, "queen", "crown_bottom", "crown_top");
  require_less(p, "queen", "crown_top", "height");
  const double rb = p.at("base_radius"), hb = p.at("base_height"), rw = p.at("waist_radius");
  const double w0 = p.at("waist_bottom"), w1 = p.at("waist_top"), rc = p.at("crown_radius");
  const double c0 = p.at("crown_bottom"), c1 = p.at("crown_top"), height = p.at("height");
  const std::vector<Vec2> corners{{0, 0},   {rb, 0},  {rb, hb}, {rw, w0},
                                  {rw, w1}, {rc, c0}, {rc, c1}, {0, height}};
  const std::vector<double> fillets{0, 0.1 * rb, 0.2 * rb, rw, rw, 0.3 * rc, 0.2 * rc, 0};
  const auto profile = filleted_profile(corners, fillets);
  o.mesh = revolve_profile(profile, false, segments, "queen");
  o.analytic_volume = profile_volume(profile);
  o.sizes = {{"neck_radius", rw},  {"waist_radius", rw}, {"wide_radius", std::min(rb, rc)},
             {"base_radius", rb},  {"base_height", hb},  {"crown_radius", rc},
             {"crown_bottom", c0}, {"crown_top", c1},    {"waist_bottom", w0},
             {"waist_top", w1},    {"height", height}};
}

// The goblet and the wine glass (the same solid; o.recipe names it in messages).
void build_goblet(const Params& p, int segments, ProceduralObject& o) {
  require_less(p, o.recipe, "stem_radius", "foot_radius");
  require_less(p, o.recipe, "stem_radius", "bowl_radius");
  require_less(p, o.recipe, "foot_thickness", "stem_top");
  require_condition(
      p.at("wall_thickness") < p.at("bowl_height") / 2 &&
          p.at("wall_thickness") < (p.at("bowl_radius") - p.at("stem_radius")) / 2,
      o.recipe,
      "wall_thickness must be below half of bowl_height and of bowl_radius - stem_radius");
  const double rf = p.at("foot_radius"), tf = p.at("foot_thickness"), rs = p.at("stem_radius");
  const double zs = p.at("stem_top"), rb = p.at("bowl_radius"), hb = p.at("bowl_height");
  const double t = p.at("wall_thickness"), rim = zs + hb;
  const double round = 0.6 * std::min(hb, rb - rs);  // outer radius of the bowl's bottom edge
  const std::vector<Vec2> corners{{0, 0},           {rf, 0},    {rf, tf},  {rs, tf},
                                  {rs, zs},         {rb, zs},   {rb, rim}, {rb - t, rim},
                                  {rb - t, zs + t}, {0, zs + t}};
  const std::vector<double> fillets{0,     0.45 * tf, 0.45 * tf, 1.5 * rs,  0.5 * rs,
                                    round, 0.45 * t,  0.45 * t,  round - t, 0};
  const auto profile = filleted_profile(corners, fillets);
  o.mesh = revolve_profile(profile, false, segments, o.recipe);
  o.analytic_volume = profile_volume(profile);
  o.sizes = {{"neck_radius", rs}, {"stem_radius", rs},   {"wide_radius", std::min(rf, rb)},
             {"foot_radius", rf}, {"bowl_radius", rb},   {"stem_bottom", tf},
             {"stem_top", zs},    {"wall_thickness", t}, {"height", rim}};
}

void build_table(const Params& p, int segments, ProceduralObject& o) {
  const double w = p.at("top_width"), d = p.at("top_depth"), t = p.at("top_thickness");
  const double h = p.at("height"), leg = p.at("leg_width");
  const double sx = p.at("leg_spacing_x"), sy = p.at("leg_spacing_y");
  require_less(p, "table", "top_thickness", "height");
  require_condition(leg < sx && leg < sy, "table",
                    "leg_width must be smaller than both leg spacings");
  require_condition(
      sx + leg < w && sy + leg < d, "table",
      "the legs (leg_spacing + leg_width) must fit under the top (top_width, top_depth)");
  const double cell = std::max({w, d, h}) / (segments / 2.0);
  std::vector<SurfaceMesh> parts{grid_box({-w / 2, -d / 2, h - t}, {w / 2, d / 2, h}, cell)};
  for (double x : {-sx / 2, sx / 2})
    for (double y : {-sy / 2, sy / 2})
      parts.push_back(
          grid_box({x - leg / 2, y - leg / 2, 0}, {x + leg / 2, y + leg / 2, h - t / 2}, cell));
  o.mesh = mesh_union(parts);
  o.analytic_volume = w * d * t + 4 * leg * leg * (h - t);
  o.sizes = {{"leg_spacing_x", sx},
             {"leg_spacing_y", sy},
             {"leg_width", leg},
             {"neck_radius", leg / 2},
             {"leg_gap_x", sx - leg},
             {"leg_gap_y", sy - leg},
             {"leg_length", h - t},
             {"top_width", w},
             {"top_depth", d},
             {"top_thickness", t},
             {"height", h}};
}

void build_monitor(const Params& p, int segments, ProceduralObject& o) {
  const double sw = p.at("screen_width"), sh = p.at("screen_height"), sd = p.at("screen_depth");
  const double zs = p.at("screen_bottom"), rc = p.at("column_radius");
  const double cx = p.at("column_x"), cy = p.at("column_y");
  const double bw = p.at("base_width"), bd = p.at("base_depth"), bt = p.at("base_thickness");
  require_less(p, "monitor", "base_thickness", "screen_bottom");
  require_condition(
      std::abs(cx) + rc < std::min(sw, bw) / 2, "monitor",
      "the column (|column_x| + column_radius) must lie inside screen_width/2 and base_width/2");
  require_condition(
      std::abs(cy) + rc < std::min(sd, bd) / 2, "monitor",
      "the column (|column_y| + column_radius) must lie inside screen_depth/2 and base_depth/2");
  const double cell = std::max({sw, sh, bw}) / (segments / 2.0);
  const double inset = std::min(bt, sh) / 2;  // the column reaches this far into base and screen
  std::vector<SurfaceMesh> parts{grid_box({-bw / 2, -bd / 2, 0}, {bw / 2, bd / 2, bt}, cell),
                                 grid_box({-sw / 2, -sd / 2, zs}, {sw / 2, sd / 2, zs + sh}, cell),
                                 cylinder(cx, cy, rc, bt - inset, zs + inset, segments, cell / 2)};
  o.mesh = mesh_union(parts);
  o.analytic_volume = bw * bd * bt + sw * sh * sd + kPi * rc * rc * (zs - bt);
  o.sizes = {{"column_radius", rc}, {"neck_radius", rc},        {"column_x", cx},
             {"column_y", cy},      {"column_length", zs - bt}, {"screen_width", sw},
             {"screen_height", sh}, {"screen_depth", sd},       {"screen_bottom", zs},
             {"base_width", bw},    {"base_depth", bd},         {"base_thickness", bt},
             {"height", zs + sh}};
}

// Volume of the handle torus inside the cylinder r < body_radius (numerical quadrature of the
// exact solids; the handle reaches the body only through its wall).
double handle_overlap_volume(double c, double major, double minor, double body_radius) {
  const int ny = 400, nz = 400;
  double volume = 0;
  for (int iy = 0; iy < ny; ++iy) {
    const double phi = -kPi / 2 + kPi * (iy + 0.5) / ny;  // y = minor sin(phi)
    const double y = minor * std::sin(phi), dy = minor * std::cos(phi) * kPi / ny;
    const double b = std::sqrt(std::max(0.0, minor * minor - y * y));
    const double wall = std::sqrt(body_radius * body_radius - y * y);
    const double reach = (major + b) * (major + b) - (c - wall) * (c - wall);
    if (reach <= 0) continue;
    const double zmax = std::sqrt(reach);
    for (int iz = 0; iz < nz; ++iz) {
      const double psi = -kPi / 2 + kPi * (iz + 0.5) / nz;
      const double dz = zmax * std::sin(psi), ddz = zmax * std::cos(psi) * kPi / nz;
      const double lo = c - std::sqrt(std::max(0.0, (major + b) * (major + b) - dz * dz));
      const double hi = c - std::sqrt(std::max(0.0, (major - b) * (major - b) - dz * dz));
      volume += std::max(0.0, std::min(hi, wall) - lo) * dy * ddz;
    }
  }
  return volume;
}

void build_mug(const Params& p, int segments, ProceduralObject& o) {
  const double rb = p.at("body_radius"), hb = p.at("body_height"), t = p.at("wall_thickness");
  const double tb = p.at("bottom_thickness"), rh = p.at("handle_radius");
  const double a = p.at("handle_thickness") / 2, depth = p.at("handle_depth"),
               zc = p.at("handle_z");
  require_condition(t < rb / 2, "mug", "wall_thickness must be below body_radius/2");
  require_less(p, "mug", "bottom_thickness", "body_height");
  require_condition(
      depth + a < 0.9 * t, "mug",
      "handle_depth + handle_thickness/2 must stay below 0.9 * wall_thickness (the handle "
      "must not reach into the cavity)");
  require_condition(2 * a < rh && depth < rh, "mug",
                    "handle_thickness and handle_depth must be below handle_radius");
  const double bottom_round = std::min(0.15 * rb, 0.5 * tb);
  require_condition(
      zc - rh - a > bottom_round && zc + rh + a < hb - t, "mug",
      "the handle (handle_z +- handle_radius + handle_thickness/2) must lie along the "
      "straight part of the wall");
  const std::vector<Vec2> corners{{0, 0}, {rb, 0}, {rb, hb}, {rb - t, hb}, {rb - t, tb}, {0, tb}};
  const std::vector<double> fillets{0, bottom_round, 0.45 * t, 0.45 * t, 0.5 * (rb - t), 0};
  const auto profile = filleted_profile(corners, fillets);
  SurfaceMesh body = revolve_profile(profile, false, segments, "mug");
  const double c = rb - depth + rh;  // handle centre line's distance from the axis
  const std::vector<ProfileSegment> ring{arc_segment({rh, 0}, a, -kPi, kPi)};
  SurfaceMesh handle = revolve_profile(ring, true, segments, "mug");
  Eigen::Matrix3d to_xz;  // the handle's axis along y: (x, y, z) -> (x, -z, y)
  to_xz << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  transform(handle, to_xz, Vec3(c, 0, zc));
  o.mesh = mesh_union({body, handle});
  const double torus_volume = 2 * kPi * kPi * rh * a * a;
  o.analytic_volume = profile_volume(profile) + torus_volume - handle_overlap_volume(c, rh, a, rb);
  o.sizes = {{"body_radius", rb},
             {"wide_radius", rb},
             {"wall_thickness", t},
             {"handle_radius", rh},
             {"handle_thickness", 2 * a},
             {"neck_radius", a},
             {"handle_hole_radius", rh - a},
             {"handle_z", zc},
             {"handle_outer_x", c + rh + a},
             {"height", hb}};
}

// --- Two rings: two flat tori fused side by side (genus 2) -------------------------------------

// Volume of the points within `a` of both centre circles (radius R, centres (+-s/2, 0) in the
// plane z = 0): the integral over the plane of the z-extent 2 sqrt(a^2 - max(rho1, rho2)^2),
// rho_i the distance of (x, y) to circle i in that plane (midpoint rule, 600 x 600 cells).
double ring_overlap_volume(double R, double a, double s) {
  const double half_x = std::max(0.0, R + a - s / 2), half_y = R + a;
  const int n = 600;
  const double dx = 2 * half_x / n, dy = 2 * half_y / n;
  double volume = 0;
  for (int i = 0; i < n; ++i) {
    const double x = -half_x + (i + 0.5) * dx;
    for (int j = 0; j < n; ++j) {
      const double y = -half_y + (j + 0.5) * dy;
      const double rho1 = std::hypot(x + s / 2, y) - R, rho2 = std::hypot(x - s / 2, y) - R;
      const double rho = std::max(rho1 * rho1, rho2 * rho2);
      if (rho < a * a) volume += 2 * std::sqrt(a * a - rho) * dx * dy;
    }
  }
  return volume;
}

void build_two_rings(const Params& p, int segments, ProceduralObject& o) {
  const double R = p.at("major_radius"), a = p.at("minor_radius"), s = p.at("spacing");
  require_less(p, "two_rings", "minor_radius", "major_radius");
  require_condition(s > 2 * (R - a) && s < 2 * (R + a), "two_rings",
                    "spacing must lie between 2 (major_radius - minor_radius) and 2 "
                    "(major_radius + minor_radius): the tubes must overlap and close the space "
                    "between the rings");
  const std::vector<ProfileSegment> profile{arc_segment({R, a}, a, -kPi, kPi)};
  SurfaceMesh left = revolve_profile(profile, true, segments, "two_rings");
  SurfaceMesh right = left;
  transform(left, Eigen::Matrix3d::Identity(), Vec3(-s / 2, 0, 0));
  transform(right, Eigen::Matrix3d::Identity(), Vec3(s / 2, 0, 0));
  o.mesh = mesh_union({left, right});
  o.analytic_volume = 2 * profile_volume(profile) - ring_overlap_volume(R, a, s);
  o.sizes = {{"major_radius", R},    {"minor_radius", a}, {"neck_radius", a},
             {"hole_radius", R - a}, {"spacing", s},      {"height", 2 * a}};
}

// ---------------------------------------------------------------------------------------------
// Thin wide parts: objects whose wide ends hold large flat discs but only small balls.

// A spool: a barrel (radius barrel_radius, length barrel_length between the flanges) between two
// flanges of radius flange_radius and thickness flange_thickness, on the z axis; hole_radius > 0
// bores an axial hole through it (0: solid).
void build_spool(const Params& p, int segments, ProceduralObject& o) {
  require_less(p, "spool", "barrel_radius", "flange_radius");
  const double rb = p.at("barrel_radius"), L = p.at("barrel_length");
  const double rf = p.at("flange_radius"), t = p.at("flange_thickness"), h = p.at("hole_radius");
  require_condition(h >= 0 && h < rb, "spool",
                    "hole_radius must be 0 (no hole) or between 0 and barrel_radius");
  const double height = 2 * t + L;
  std::vector<ProfileSegment> profile;
  if (h > 0) {
    const std::vector<Vec2> corners{{h, 0},      {rf, 0},     {rf, t},      {rb, t},
                                    {rb, t + L}, {rf, t + L}, {rf, height}, {h, height}};
    for (std::size_t i = 0; i < corners.size(); ++i)
      profile.push_back(line_segment(corners[i], corners[(i + 1) % corners.size()]));
    o.mesh = revolve_profile(profile, true, segments, "spool");
  } else {
    const std::vector<Vec2> corners{{0, 0},      {rf, 0},     {rf, t},      {rb, t},
                                    {rb, t + L}, {rf, t + L}, {rf, height}, {0, height}};
    for (std::size_t i = 0; i + 1 < corners.size(); ++i)
      profile.push_back(line_segment(corners[i], corners[i + 1]));
    o.mesh = revolve_profile(profile, false, segments, "spool");
  }
  o.analytic_volume = profile_volume(profile);
  // The largest flat disc in a flange: about its centre in its mid-plane (radius flange_radius)
  // for a solid spool; with a hole, about a point midway across the annulus.
  const double disc = h > 0 ? (rf - h) / 2 : rf;
  o.sizes = {{"barrel_radius", rb}, {"neck_radius", rb},           {"barrel_length", L},
             {"flange_radius", rf}, {"flange_thickness", t},       {"hole_radius", h},
             {"disc_radius", disc}, {"disc_centre_height", t / 2}, {"ball_radius", t / 2},
             {"height", height}};
}

// A bar (radius bar_radius, length bar_length between the plates) between two square plates
// (side plate_width, thickness plate_thickness) normal to the z axis.
void build_plate_dumbbell(const Params& p, int segments, ProceduralObject& o) {
  const double r = p.at("bar_radius"), L = p.at("bar_length");
  const double w = p.at("plate_width"), t = p.at("plate_thickness");
  require_condition(2 * r < w, "plate_dumbbell", "2 bar_radius must be smaller than plate_width");
  const double height = 2 * t + L;
  const double cell = std::max(w, height) / (segments / 2.0);
  std::vector<SurfaceMesh> parts{grid_box({-w / 2, -w / 2, 0}, {w / 2, w / 2, t}, cell),
                                 grid_box({-w / 2, -w / 2, t + L}, {w / 2, w / 2, height}, cell),
                                 cylinder(0, 0, r, t / 2, t + L + t / 2, segments, cell / 2)};
  o.mesh = mesh_union(parts);
  o.analytic_volume = 2 * w * w * t + kPi * r * r * L;
  o.sizes = {{"bar_radius", r},
             {"neck_radius", r},
             {"bar_length", L},
             {"plate_width", w},
             {"plate_thickness", t},
             {"disc_radius", w / 2},  // the square's inscribed circle, in the plate's mid-plane
             {"disc_centre_height", t / 2},
             {"ball_radius", t / 2},
             {"height", height}};
}

const std::vector<Recipe>& recipes() {
  static const std::vector<Recipe> table{
      {"dumbbell", {{"R", 0.05}, {"r", 0.015}, {"L", 0.1}}, build_dumbbell},
      {"torus", {{"major_radius", 0.08}, {"minor_radius", 0.02}}, build_torus},
      {"bottle",
       {{"body_radius", 0.04},
        {"body_height", 0.17},
        {"shoulder_height", 0.05},
        {"neck_radius", 0.014},
        {"neck_length", 0.07}},
       build_bottle},
      {"queen",
       {{"base_radius", 0.05},
        {"base_height", 0.025},
        {"waist_radius", 0.016},
        {"waist_bottom", 0.1},
        {"waist_top", 0.14},
        {"crown_radius", 0.04},
        {"crown_bottom", 0.2},
        {"crown_top", 0.225},
        {"height", 0.25}},
       build_queen},
      {"goblet",
       {{"foot_radius", 0.04},
        {"foot_thickness", 0.006},
        {"stem_radius", 0.01},
        {"stem_top", 0.08},
        {"bowl_radius", 0.045},
        {"bowl_height", 0.08},
        {"wall_thickness", 0.004}},
       build_goblet},
      {"table",
       {{"top_width", 0.5},
        {"top_depth", 0.35},
        {"top_thickness", 0.03},
        {"height", 0.4},
        {"leg_width", 0.03},
        {"leg_spacing_x", 0.42},
        {"leg_spacing_y", 0.27}},
       build_table},
      {"monitor",
       {{"screen_width", 0.45},
        {"screen_height", 0.28},
        {"screen_depth", 0.03},
        {"screen_bottom", 0.16},
        {"column_radius", 0.012},
        {"column_x", 0},
        {"column_y", 0},
        {"base_width", 0.24},
        {"base_depth", 0.18},
        {"base_thickness", 0.015}},
       build_monitor},
      {"mug",
       {{"body_radius", 0.042},
        {"body_height", 0.1},
        {"wall_thickness", 0.012},
        {"bottom_thickness", 0.01},
        {"handle_radius", 0.03},
        {"handle_thickness", 0.012},
        {"handle_depth", 0.003},
        {"handle_z", 0.05}},
       build_mug},
      {"two_rings",
       {{"major_radius", 0.035}, {"minor_radius", 0.008}, {"spacing", 0.074}},
       build_two_rings},
      // Thin wide parts (flat-disc ends).
      {"spool",
       {{"barrel_radius", 0.01},
        {"barrel_length", 0.04},
        {"flange_radius", 0.03},
        {"flange_thickness", 0.001},
        {"hole_radius", 0}},
       build_spool},
      {"wineglass",
       {{"foot_radius", 0.035},
        {"foot_thickness", 0.003},
        {"stem_radius", 0.005},
        {"stem_top", 0.08},
        {"bowl_radius", 0.04},
        {"bowl_height", 0.09},
        {"wall_thickness", 0.0015}},
       build_goblet},
      {"plate_dumbbell",
       {{"bar_radius", 0.01},
        {"bar_length", 0.08},
        {"plate_width", 0.08},
        {"plate_thickness", 0.004}},
       build_plate_dumbbell},
  };
  return table;
}

const Recipe& find_recipe(const std::string& name) {
  for (const auto& r : recipes())
    if (r.name == name) return r;
  std::string known;
  for (const auto& r : recipes()) known += (known.empty() ? "" : ", ") + r.name;
  throw InputError("unknown procedural recipe '" + name + "' (known: " + known + ")");
}

}  // namespace

std::vector<std::string> procedural_recipes() {
  std::vector<std::string> names;
  for (const auto& r : recipes()) names.push_back(r.name);
  return names;
}

std::map<std::string, double> procedural_defaults(const std::string& recipe) {
  const Recipe& r = find_recipe(recipe);
  return {r.defaults.begin(), r.defaults.end()};
}

ProceduralObject make_procedural(const std::string& recipe,
                                 const std::map<std::string, double>& params, int resolution) {
  const Recipe& r = find_recipe(recipe);
  Params values(r.defaults.begin(), r.defaults.end());
  for (const auto& [key, value] : params) {
    auto it = values.find(key);
    if (it == values.end()) {
      std::string known;
      for (const auto& [name, _] : r.defaults) known += (known.empty() ? "" : ", ") + name;
      throw InputError(recipe + ": unknown parameter '" + key + "' (known: " + known + ")");
    }
    it->second = value;
  }
  for (const auto& [key, value] : values) {
    const bool may_be_zero = key == "column_x" || key == "column_y" || key == "hole_radius";
    if (!std::isfinite(value) || (may_be_zero ? false : !(value > 0)))
      throw InputError(recipe + ": parameter " + key + " must be a positive finite number (got " +
                       number_text(value) + ")");
  }
  if (resolution < 0 || (resolution > 0 && resolution < 8) || resolution > 1024)
    throw InputError(recipe + ": resolution must be 0 (default) or between 8 and 1024 (got " +
                     std::to_string(resolution) + ")");
  ProceduralObject object;
  object.recipe = recipe;
  object.params = values;
  r.build(values, resolution == 0 ? kDefaultResolution : resolution, object);
  return object;
}

}  // namespace cagebench
