#include "cagebench/robots/gripper.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/base/json_read.hpp"
#include "cagebench/base/number_range.hpp"
#include "cagebench/geometry/json_points.hpp"
#include "cagebench/geometry/segment_distance.hpp"
#include "cagebench/robots/no_caging_loop.hpp"
#include "cagebench/robots/urdf_gripper.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>

namespace cagebench {

using nlohmann::json;

NoCagingLoop::NoCagingLoop(const std::string& gripper, double phi, const std::string& problem)
    : std::runtime_error("gripper " + gripper + " has no caging loop at phi = " + number_text(phi) +
                         ": " + problem),
      phi_(phi),
      problem_(problem) {}

namespace {

// The window is checked at this many equal steps along the finger range (and both its ends).
constexpr int kWindowChecks = 16;

// URDF convention: R = Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Isometry3d read_frame(const JsonField& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = read_vec3(f.member("xyz"));
  if (const auto rpy_field = f.optional_member("rpy")) {
    const Vec3 rpy = read_vec3(*rpy_field);
    t.linear() =
        (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
            .toRotationMatrix();
  }
  return t;
}

Vec3 box_corner_local(const BoxPart& box, double sx, double sy, double sz) {
  return box.center +
         Vec3(sx * box.half_extents.x(), sy * box.half_extents.y(), sz * box.half_extents.z());
}

const BoxPart* find_box(const GripperModel& model, const std::string& link,
                        const std::string& box) {
  for (const GripperLink& l : model.links)
    if (l.name == link)
      for (const BoxPart& b : l.boxes)
        if (b.name == box) return &b;
  return nullptr;
}

// ---- Planar geometry of the mid-plane section (palm frame, z = 0) ----

using V2 = Eigen::Vector2d;

double cross2(const V2& a, const V2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// The section of a box by the palm's plane z = 0: a rectangle with centre c, unit axes u, v.
struct Rect {
  V2 c, u, v;
  double hx = 0, hy = 0;
  // Inside or on the boundary, enlarged by tol (negative tol: strictly inside by |tol|).
  bool contains(const V2& p, double tol) const {
    const V2 d = p - c;
    return std::abs(d.dot(u)) <= hx + tol && std::abs(d.dot(v)) <= hy + tol;
  }
  std::array<V2, 4> corners() const {
    return {c - hx * u - hy * v, c + hx * u - hy * v, c + hx * u + hy * v, c - hx * u + hy * v};
  }
};

std::vector<Rect> mid_plane_sections(const GripperModel& model, double phi) {
  const auto frames = link_frames(model, phi);
  std::vector<Rect> rects;
  for (const GripperLink& link : model.links) {
    const Eigen::Isometry3d& t = frames.at(link.name);
    for (const BoxPart& box : link.boxes) {
      const Vec3 centre = t * box.center;
      if (std::abs(centre.z()) >= box.half_extents.z()) continue;  // misses the mid-plane
      Rect r;
      r.c = centre.head<2>();
      r.u = t.linear().col(0).head<2>().normalized();
      r.v = t.linear().col(1).head<2>().normalized();
      r.hx = box.half_extents.x();
      r.hy = box.half_extents.y();
      rects.push_back(r);
    }
  }
  return rects;
}

V2 pad_corner_palm(const GripperModel& model, const std::map<std::string, Eigen::Isometry3d>& fr,
                   const BoxCorner& corner) {
  const BoxPart* box = find_box(model, corner.link, corner.box);
  return (fr.at(corner.link) * box_corner_local(*box, corner.sx, corner.sy, 0)).head<2>();
}

// First entry of the ray s + t d (t > 0) into any rectangle; infinity when none is hit.
double ray_to_rects(const std::vector<Rect>& rects, const V2& s, const V2& d) {
  double best = std::numeric_limits<double>::infinity();
  for (const Rect& r : rects) {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool miss = false;
    for (int k = 0; k < 2 && !miss; ++k) {
      const V2& axis = k == 0 ? r.u : r.v;
      const double h = k == 0 ? r.hx : r.hy;
      const double o = (s - r.c).dot(axis);
      const double dd = d.dot(axis);
      if (std::abs(dd) < 1e-15) {
        if (std::abs(o) >= h) miss = true;
        continue;
      }
      double t1 = (-h - o) / dd, t2 = (h - o) / dd;
      if (t1 > t2) std::swap(t1, t2);
      lo = std::max(lo, t1);
      hi = std::min(hi, t2);
    }
    if (miss || hi <= 1e-12 || lo >= hi) continue;
    best = std::min(best, std::max(lo, 0.0));
  }
  return best;
}

V2 window_point_palm(const GripperModel& model, double phi) {
  const auto fr = link_frames(model, phi);
  const V2 a = pad_corner_palm(model, fr, model.pad_corners[0]);
  const V2 b = pad_corner_palm(model, fr, model.pad_corners[1]);
  const V2 m = 0.5 * (a + b);
  const double t = ray_to_rects(mid_plane_sections(model, phi), m, V2(-1, 0));
  if (!std::isfinite(t)) throw NoCagingLoop(model.name, phi, "nothing behind the pad gap");
  return m + 0.5 * t * V2(-1, 0);
}

// The boundary of the free window around `seed`: the union of the rectangles plus the virtual
// wall from b to a, as a vertex cycle traversed with the window on the left (counter-clockwise).
// Rectangle edges are split at every crossing; a piece is kept when exactly one of its sides is
// occupied, and directed so that the free side is on its left. Throws NoCagingLoop (of `model`
// at `phi`) when the boundary does not close around the seed.
std::vector<V2> window_boundary(const GripperModel& model, double phi,
                                const std::vector<Rect>& rects, const V2& a, const V2& b,
                                const V2& seed) {
  constexpr double kMerge = 1e-9;  // vertices closer than this are one vertex
  constexpr double kSide = 1e-7;   // probe offset to tell the free side of an edge
  struct Seg {
    V2 p, q;
    bool wall;
  };
  std::vector<Seg> segs;
  for (const Rect& r : rects) {
    const auto c = r.corners();
    for (int i = 0; i < 4; ++i) segs.push_back({c[i], c[(i + 1) % 4], false});
  }
  const bool has_wall = (a - b).norm() > kMerge;
  if (has_wall) segs.push_back({b, a, true});

  std::vector<V2> verts;
  auto vertex_id = [&](const V2& p) {
    for (std::size_t i = 0; i < verts.size(); ++i)
      if ((verts[i] - p).norm() < kMerge) return static_cast<int>(i);
    verts.push_back(p);
    return static_cast<int>(verts.size() - 1);
  };
  std::set<std::pair<int, int>> directed;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const V2 p = segs[i].p, r = segs[i].q - segs[i].p;
    std::vector<double> ts = {0.0, 1.0};
    for (std::size_t j = 0; j < segs.size(); ++j) {
      if (j == i) continue;
      const V2 q = segs[j].p, w = segs[j].q - segs[j].p;
      const double denom = cross2(r, w);
      if (std::abs(denom) > 1e-14 * r.norm() * w.norm()) {
        const double t = cross2(q - p, w) / denom;
        const double s = cross2(q - p, r) / denom;
        if (t > 0 && t < 1 && s > -1e-9 && s < 1 + 1e-9) ts.push_back(t);
      } else if (std::abs(cross2(q - p, r)) / r.norm() < 1e-12) {
        for (const V2& x : {q, V2(q + w)}) {
          const double t = (x - p).dot(r) / r.squaredNorm();
          if (t > 0 && t < 1) ts.push_back(t);
        }
      }
    }
    std::sort(ts.begin(), ts.end());
    for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
      const V2 from = p + ts[k] * r, to = p + ts[k + 1] * r;
      if ((to - from).norm() < kMerge) continue;
      const V2 mid = 0.5 * (from + to);
      const V2 dir = (to - from).normalized();
      const V2 left = V2(-dir.y(), dir.x());
      bool reverse = false;
      if (segs[i].wall) {
        bool buried = false;
        for (const Rect& rect : rects) buried = buried || rect.contains(mid, -kMerge);
        if (buried) continue;
      } else {
        bool occupied_left = false, occupied_right = false;
        for (const Rect& rect : rects) {
          occupied_left = occupied_left || rect.contains(mid + kSide * left, 0);
          occupied_right = occupied_right || rect.contains(mid - kSide * left, 0);
        }
        if (occupied_left == occupied_right) continue;  // not on the boundary of the union
        reverse = occupied_left;                        // keep the free side on the left
      }
      const int u = vertex_id(from), v = vertex_id(to);
      if (u == v) continue;
      directed.insert(reverse ? std::make_pair(v, u) : std::make_pair(u, v));
    }
  }
  std::vector<std::pair<int, int>> edges(directed.begin(), directed.end());
  std::vector<std::vector<int>> out(verts.size());
  for (std::size_t e = 0; e < edges.size(); ++e) out[edges[e].first].push_back(static_cast<int>(e));

  // The first boundary edge seen from the seed towards -x, with the seed on its left.
  const V2 ray(-1, 0);
  int start = -1;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const V2 p = verts[edges[e].first], w = verts[edges[e].second] - p;
    if (cross2(w, seed - p) <= 0) continue;
    const double denom = cross2(ray, w);
    if (std::abs(denom) < 1e-15) continue;
    const double t = cross2(p - seed, w) / denom;
    const double s = cross2(p - seed, ray) / denom;
    if (t > 0 && s >= 0 && s <= 1 && t < best) {
      best = t;
      start = static_cast<int>(e);
    }
  }
  if (start < 0) throw NoCagingLoop(model.name, phi, "the window is not enclosed");

  std::vector<V2> cycle;
  int current = start;
  for (std::size_t guard = 0; guard <= edges.size() + 1; ++guard) {
    cycle.push_back(verts[edges[current].first]);
    const int v = edges[current].second;
    const V2 d_in = verts[edges[current].first] - verts[v];
    int next = -1;
    double best_turn = std::numeric_limits<double>::infinity();
    for (int e : out[v]) {
      const V2 d_out = verts[edges[e].second] - verts[v];
      double cw = -std::atan2(cross2(d_in, d_out), d_in.dot(d_out));
      if (cw <= 1e-12) cw += 2 * M_PI;
      if (cw < best_turn) {
        best_turn = cw;
        next = e;
      }
    }
    if (next < 0) throw NoCagingLoop(model.name, phi, "the window boundary is open");
    if (next == start) return cycle;
    current = next;
  }
  throw NoCagingLoop(model.name, phi, "the window boundary does not close");
}

// Drops interior vertices where the polyline runs straight on (the end points stay).
std::vector<V2> drop_straight_vertices(const std::vector<V2>& pts) {
  if (pts.size() < 3) return pts;
  std::vector<V2> outp = {pts.front()};
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    const V2 d1 = pts[i] - outp.back(), d2 = pts[i + 1] - pts[i];
    if (std::abs(cross2(d1, d2)) <= 1e-12 * d1.norm() * d2.norm() && d1.dot(d2) > 0) continue;
    outp.push_back(pts[i]);
  }
  outp.push_back(pts.back());
  return outp;
}

Polyline tool_curve_palm(const GripperModel& model, double phi) {
  const auto fr = link_frames(model, phi);
  const V2 a = pad_corner_palm(model, fr, model.pad_corners[0]);
  const V2 b = pad_corner_palm(model, fr, model.pad_corners[1]);
  const std::vector<V2> cycle = window_boundary(model, phi, mid_plane_sections(model, phi), a, b,
                                                window_point_palm(model, phi));
  auto index_of = [&](const V2& p) {
    for (std::size_t i = 0; i < cycle.size(); ++i)
      if ((cycle[i] - p).norm() < 1e-8) return static_cast<long>(i);
    return -1L;
  };
  const long ia = index_of(a), ib = index_of(b);
  if (ia < 0 || ib < 0)
    throw NoCagingLoop(model.name, phi, "a pad corner is not on the window boundary");
  const long n = static_cast<long>(cycle.size());
  std::vector<V2> tool;
  for (long k = 0; k < n; ++k) tool.push_back(cycle[(ia + k) % n]);
  const long b_at = (ib - ia + n) % n;
  if ((a - b).norm() >= 1e-9) {
    if (b_at != n - 1) throw NoCagingLoop(model.name, phi, "the pad gap does not close the window");
  } else {
    tool.push_back(a);  // touching pads: the curve closes on itself
  }
  tool = drop_straight_vertices(tool);
  Polyline curve;
  for (const V2& p : tool) curve.emplace_back(p.x(), p.y(), 0.0);
  return curve;
}

double max_point_speed(const GripperModel& model) {
  const int samples = 16;
  const double h = 1e-6;
  double best = 0;
  for (int i = 0; i <= samples; ++i) {
    const double phi = std::clamp(model.phi_min + (model.phi_max - model.phi_min) * i / samples,
                                  model.phi_min + h, model.phi_max - h);
    const auto f0 = link_frames(model, phi - h), f1 = link_frames(model, phi + h);
    for (const GripperLink& link : model.links)
      for (const BoxPart& box : link.boxes)
        for (int c = 0; c < 8; ++c) {
          const Vec3 p = box_corner_local(box, c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
          best = std::max(best, (f1.at(link.name) * p - f0.at(link.name) * p).norm() / (2 * h));
        }
  }
  return best;
}

}  // namespace

GapFunction read_gap_function(const JsonField& g) {
  GapFunction f;
  f.model = GapModel::kTransmission;
  f.r = g.member("r").positive();
  f.theta0 = g.member("theta0").number();
  f.t0 = g.member("t0").number();
  f.usable_max = g.member("usable_max").number();
  return f;
}

std::string default_gripper_path() {
  if (const char* dir = std::getenv("CAGEBENCH_ROBOTS_DIR"); dir && *dir)
    return std::string(dir) + "/pr2_gripper.urdf.json";
  const std::string source = std::string(CAGEBENCH_ROBOTS_DIR) + "/pr2_gripper.urdf.json";
  if (std::filesystem::exists(source)) return source;
  return std::string(CAGEBENCH_INSTALLED_ROBOTS_DIR) + "/pr2_gripper.urdf.json";
}

GripperModel load_gripper(const std::string& path) {
  const json document = read_json_file(path);
  if (is_urdf_annotation(document)) return gripper_from_annotation(document, path);
  return gripper_from_json(document, path);
}

GripperModel gripper_from_json(const json& document, const std::string& what) {
  GripperModel m;
  const JsonField j(document, what);
  if (const auto format = j.optional_member("format");
      format && (!format->is_string() || format->string() != "cagebench-gripper-1"))
    format->fail("expected \"cagebench-gripper-1\"");
  m.name = j.member("name").non_empty_string();
  const JsonField base_link = j.member("base_link");
  m.base_link = base_link.non_empty_string();

  const JsonField links = j.member("links");
  if (links.require_array() == 0) links.fail("expected at least one link");
  std::set<std::string> link_names;
  for (const JsonField& l : links.elements()) {
    GripperLink link;
    const JsonField name = l.member("name");
    link.name = name.non_empty_string();
    if (!link_names.insert(link.name).second) name.fail("duplicate link " + link.name);
    std::set<std::string> box_names;
    for (const JsonField& b : l.member("boxes").elements()) {
      BoxPart box;
      const JsonField box_name = b.member("name");
      box.name = box_name.non_empty_string();
      if (!box_names.insert(box.name).second) box_name.fail("duplicate box " + box.name);
      box.center = read_vec3(b.member("center"));
      const JsonField half_extents = b.member("half_extents");
      box.half_extents = read_vec3(half_extents);
      if (box.half_extents.minCoeff() <= 0) half_extents.fail("expected positive numbers");
      link.boxes.push_back(box);
    }
    m.links.push_back(link);
  }
  if (!link_names.count(m.base_link)) base_link.fail("no link named " + m.base_link);

  const JsonField finger_angle_joint = j.member("finger_angle_joint");
  m.finger_angle_joint = finger_angle_joint.non_empty_string();
  std::vector<GripperJoint> unordered;
  std::set<std::string> children;
  bool found_driver = false;
  for (const JsonField& jf : j.member("joints").elements()) {
    GripperJoint joint;
    joint.name = jf.member("name").non_empty_string();
    const JsonField type = jf.member("type");
    if (!type.is_string() || (type.string() != "revolute" && type.string() != "fixed"))
      type.fail("expected revolute or fixed");
    joint.type = type.string() == "revolute" ? JointType::kRevolute : JointType::kFixed;
    const JsonField parent = jf.member("parent");
    const JsonField child = jf.member("child");
    joint.parent = parent.non_empty_string();
    joint.child = child.non_empty_string();
    if (!link_names.count(joint.parent)) parent.fail("no link named " + joint.parent);
    if (!link_names.count(joint.child)) child.fail("no link named " + joint.child);
    if (joint.child == m.base_link || !children.insert(joint.child).second)
      child.fail("link " + joint.child + " has more than one parent");
    joint.origin = read_frame(jf.member("origin"));
    if (joint.type == JointType::kRevolute) {
      const JsonField axis_field = jf.member("axis");
      const Vec3 axis = read_vec3(axis_field);
      if (axis.norm() < 1e-9) axis_field.fail("expected a non-zero vector");
      joint.axis = axis.normalized();
      if (joint.name == m.finger_angle_joint) {
        found_driver = true;
        const JsonField range = jf.member("range");
        if (!range.is_array() || range.require_array() != 2) range.fail("expected [lower, upper]");
        m.phi_min = range.element(0).number();
        m.phi_max = range.element(1).number();
        if (!(m.phi_min < m.phi_max)) range.fail("expected lower < upper");
      } else {
        const JsonField mimic = jf.member("mimic");
        const JsonField mimic_joint = mimic.member("joint");
        if (mimic_joint.non_empty_string() != m.finger_angle_joint)
          mimic_joint.fail("expected the finger angle joint " + m.finger_angle_joint);
        if (const auto multiplier = mimic.optional_member("multiplier"))
          joint.multiplier = multiplier->number();
        if (const auto offset = mimic.optional_member("offset")) joint.offset = offset->number();
      }
    }
    unordered.push_back(joint);
  }
  if (!found_driver) finger_angle_joint.fail("no revolute joint named " + m.finger_angle_joint);
  m.joints = unordered;

  const JsonField tool = j.member("tool_frame");
  const JsonField tool_parent = tool.member("parent");
  if (tool_parent.non_empty_string() != m.base_link)
    tool_parent.fail("expected the base link " + m.base_link);
  m.tool_frame = read_frame(tool);

  m.gap = read_gap_function(j.member("gap_function"));

  const JsonField loop = j.member("caging_loop");
  const JsonField corners = loop.member("pad_corners");
  if (corners.require_array() != 2) corners.fail("expected 2 corners");
  for (std::size_t i = 0; i < 2; ++i) {
    const JsonField cf = corners.element(i);
    BoxCorner c;
    c.link = cf.member("link").non_empty_string();
    c.box = cf.member("box").non_empty_string();
    if (!find_box(m, c.link, c.box)) cf.fail("no box " + c.box + " in link " + c.link);
    const JsonField signs = cf.member("corner");
    if (!signs.is_array() || signs.require_array() != 2) signs.fail("expected [sx, sy]");
    c.sx = signs.element(0).number();
    c.sy = signs.element(1).number();
    if (std::abs(std::abs(c.sx) - 1) > 0 || std::abs(std::abs(c.sy) - 1) > 0)
      signs.fail("expected signs -1 or 1");
    m.pad_corners[i] = c;
  }

  if (const auto pairs = j.optional_member("ignore_self_collision")) {
    if (!pairs->is_array()) pairs->fail("expected an array of link pairs");
    for (const JsonField& pair : pairs->elements()) {
      if (!pair.is_array() || pair.require_array() != 2 || !pair.element(0).is_string() ||
          !pair.element(1).is_string())
        pair.fail("expected [link, link]");
      const std::string a = pair.element(0).string(), b = pair.element(1).string();
      for (const std::string& name : {a, b})
        if (!link_names.count(name)) pair.fail("no link named " + name);
      m.ignored_self_pairs.emplace_back(a, b);
    }
  }

  complete_gripper_model(m, [&](const std::string& element, const std::string& problem) {
    if (element == "links") links.fail(problem);
    if (element == "caging_loop") loop.fail(problem);
    j.fail_at(element, problem);
  });
  return m;
}

void complete_gripper_model(
    GripperModel& m,
    const std::function<void(const std::string& element, const std::string& problem)>& fail) {
  // Order the joints from the base outwards; every other link must be reached.
  const std::vector<GripperJoint> unordered = std::move(m.joints);
  m.joints.clear();
  std::set<std::string> placed = {m.base_link};
  while (m.joints.size() < unordered.size()) {
    bool progress = false;
    for (const GripperJoint& joint : unordered)
      if (placed.count(joint.parent) && !placed.count(joint.child)) {
        m.joints.push_back(joint);
        placed.insert(joint.child);
        progress = true;
      }
    if (!progress) fail("joints", "the joints do not form a tree rooted at " + m.base_link);
  }
  for (const GripperLink& link : m.links)
    if (!placed.count(link.name)) fail("links", "link " + link.name + " is attached by no joint");

  // The caging loop lives in the palm's mid-plane: every joint must turn about the palm's z or
  // slide within the palm plane.
  for (double phi : {m.phi_min, 0.5 * (m.phi_min + m.phi_max), m.phi_max}) {
    const auto frames = link_frames(m, phi);
    for (std::size_t i = 0; i < m.joints.size(); ++i) {
      const GripperJoint& joint = m.joints[i];
      const Eigen::Matrix3d r = frames.at(joint.child).linear();
      if (std::abs(std::abs(r(2, 2)) - 1) > 1e-9)
        fail("joints." + joint.name,
             "every joint must turn about the palm's z axis (planar gripper)");
      if (joint.type == JointType::kPrismatic &&
          std::abs((frames.at(joint.parent).linear() * joint.origin.linear() * joint.axis).z()) >
              1e-9)
        fail("joints." + joint.name,
             "a sliding joint must move within the palm plane (planar gripper)");
    }
  }
  m.thinnest_box = std::numeric_limits<double>::infinity();
  for (const GripperLink& link : m.links)
    for (const BoxPart& box : link.boxes)
      m.thinnest_box = std::min(m.thinnest_box, 2 * box.half_extents.minCoeff());
  m.max_point_speed = max_point_speed(m);
  // The window must close at every angle checked along the finger range; between them a pose
  // can still find it open (NoCagingLoop), which its reader or the search reports.
  for (int i = 0; i <= kWindowChecks; ++i) {
    const double phi =
        i == kWindowChecks ? m.phi_max : m.phi_min + (m.phi_max - m.phi_min) * i / kWindowChecks;
    try {
      tool_curve_palm(m, phi);
    } catch (const NoCagingLoop& e) {
      fail("caging_loop", e.problem() + " at phi = " + number_text(phi));
    }
  }
  if (m.gap.model == GapModel::kPadDistance) {
    m.gap.usable_max = pad_gap(m, m.phi_max);
    if (!(pad_gap(m, m.phi_min) < m.gap.usable_max))
      fail("caging_loop", "the pad gap does not grow from the closed to the open phi");
  }
}

std::map<std::string, Eigen::Isometry3d> link_frames(const GripperModel& model, double phi) {
  phi = std::clamp(phi, model.phi_min, model.phi_max);
  std::map<std::string, Eigen::Isometry3d> frames;
  frames[model.base_link] = Eigen::Isometry3d::Identity();
  for (const GripperJoint& joint : model.joints) {
    Eigen::Isometry3d t = frames.at(joint.parent) * joint.origin;
    const double q = joint.multiplier * phi + joint.offset;
    if (joint.type == JointType::kRevolute)
      t.rotate(Eigen::AngleAxisd(q, joint.axis));
    else if (joint.type == JointType::kPrismatic)
      t.translate(q * joint.axis);
    frames[joint.child] = t;
  }
  return frames;
}

std::vector<LinkBox> link_boxes(const GripperModel& model, const GripperPose& pose) {
  const auto frames = link_frames(model, pose.phi);
  std::vector<LinkBox> out;
  for (const GripperLink& link : model.links) {
    const Eigen::Isometry3d t = pose.palm * frames.at(link.name);
    for (const BoxPart& box : link.boxes)
      out.push_back({link.name, box.name, {t * box.center, t.linear(), box.half_extents}});
  }
  return out;
}

double gap(const GripperModel& model, double phi) {
  if (model.gap.model == GapModel::kPadDistance) return pad_gap(model, phi);
  const GapFunction& g = model.gap;
  return 2 * (g.t0 + g.r * (std::sin(phi + g.theta0) - std::sin(g.theta0)));
}

double phi_for_gap(const GripperModel& model, double gap_value) {
  if (model.gap.model == GapModel::kPadDistance) {
    // Bisection on the growing pad gap; 60 halvings reach the double precision of the range.
    double lo = model.phi_min, hi = model.phi_max;
    if (gap_value <= pad_gap(model, lo)) return lo;
    if (gap_value >= pad_gap(model, hi)) return hi;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (pad_gap(model, mid) < gap_value ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
  const GapFunction& g = model.gap;
  const double s = std::clamp((gap_value / 2 - g.t0) / g.r + std::sin(g.theta0), -1.0, 1.0);
  return std::clamp(std::asin(s) - g.theta0, model.phi_min, model.phi_max);
}

double pad_gap(const GripperModel& model, double phi) {
  const auto fr = link_frames(model, phi);
  return (pad_corner_palm(model, fr, model.pad_corners[0]) -
          pad_corner_palm(model, fr, model.pad_corners[1]))
      .norm();
}

Eigen::Isometry3d tool_pose(const GripperModel& model, const GripperPose& pose) {
  return pose.palm * model.tool_frame;
}

Vec3 window_point(const GripperModel& model, const GripperPose& pose) {
  const V2 p = window_point_palm(model, pose.phi);
  return pose.palm * Vec3(p.x(), p.y(), 0);
}

bool self_collision(const GripperModel& model, const GripperPose& pose) {
  const auto boxes = link_boxes(model, pose);
  auto ignored = [&](const std::string& a, const std::string& b) {
    for (const auto& [x, y] : model.ignored_self_pairs)
      if ((x == a && y == b) || (x == b && y == a)) return true;
    return false;
  };
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t k = i + 1; k < boxes.size(); ++k)
      if (boxes[i].link != boxes[k].link && !ignored(boxes[i].link, boxes[k].link) &&
          boxes_overlap(boxes[i].box, boxes[k].box))
        return true;
  return false;
}

Loop caging_loop(const GripperModel& model, const GripperPose& pose) {
  Polyline curve = tool_curve_palm(model, pose.phi);
  for (Vec3& p : curve) p = pose.palm * p;
  return Loop{{curve}};
}

json pose_to_json(const GripperModel& model, const GripperPose& pose) {
  const Eigen::Matrix3d r = pose.palm.linear();
  const Eigen::Quaterniond q(r);
  json rows = json::array();
  for (int i = 0; i < 3; ++i) rows.push_back({r(i, 0), r(i, 1), r(i, 2)});
  return {{"position",
           {pose.palm.translation().x(), pose.palm.translation().y(), pose.palm.translation().z()}},
          {"rotation", rows},
          {"quaternion", {q.w(), q.x(), q.y(), q.z()}},
          {"phi", pose.phi},
          {"gap", gap(model, pose.phi)}};
}

GripperPose pose_from_json(const json& j, const std::string& what) {
  return read_gripper_pose(JsonField(j, what));
}

GripperPose read_gripper_pose(const JsonField& f) {
  GripperPose pose;
  pose.palm.translation() = read_vec3(f.member("position"));
  if (const auto rows = f.optional_member("rotation"))
    pose.palm.linear() = read_rotation_rows(*rows);
  else
    pose.palm.linear() = read_quaternion(f.member("quaternion")).toRotationMatrix();
  pose.phi = f.member("phi").number();
  return pose;
}

namespace {

// One hand's tool curve extended at both ends along the pads' inner faces to their front
// corners (the corners opposite the gap corners in the box's x), in the world.
Polyline hand_outline(const GripperModel& model, const GripperPose& pose) {
  Polyline tool = caging_loop(model, pose).tools.front();
  const auto fr = link_frames(model, pose.phi);
  std::array<Vec3, 2> front;
  for (int k = 0; k < 2; ++k) {
    BoxCorner c = model.pad_corners[k];
    c.sx = -c.sx;
    const V2 p = pad_corner_palm(model, fr, c);
    front[k] = pose.palm * Vec3(p.x(), p.y(), 0.0);
  }
  if ((front[0] - tool.front()).norm() > 1e-12) tool.insert(tool.begin(), front[0]);
  if ((front[1] - tool.back()).norm() > 1e-12) tool.push_back(front[1]);
  return tool;
}

// Splits a polyline at its arc-length middle (a vertex is inserted there); returns the index of
// the middle vertex.
std::size_t split_at_middle(Polyline& line) {
  double total = 0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) total += (line[i + 1] - line[i]).norm();
  double walked = 0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const double len = (line[i + 1] - line[i]).norm();
    if (walked + len >= 0.5 * total && len > 0) {
      const double t = (0.5 * total - walked) / len;
      if (t <= 1e-12) return i;
      if (t >= 1 - 1e-12) return i + 1;
      line.insert(line.begin() + static_cast<long>(i) + 1, line[i] + t * (line[i + 1] - line[i]));
      return i + 1;
    }
    walked += len;
  }
  return line.size() / 2;
}

// A point on a polyline: segment index and parameter, and the point itself.
struct LinePoint {
  std::size_t segment = 0;
  double t = 0;
  Vec3 point = Vec3::Zero();
};

// The closest pair of points between the sub-polylines a[a_first..a_last] and
// b[b_first..b_last] (vertex index ranges).
std::pair<LinePoint, LinePoint> closest_between(const Polyline& a, std::size_t a_first,
                                                std::size_t a_last, const Polyline& b,
                                                std::size_t b_first, std::size_t b_last) {
  std::pair<LinePoint, LinePoint> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = a_first; i < a_last; ++i)
    for (std::size_t j = b_first; j < b_last; ++j) {
      const auto [s, t] = closest_segment_parameters(a[i], a[i + 1], b[j], b[j + 1]);
      const Vec3 pa = a[i] + s * (a[i + 1] - a[i]), pb = b[j] + t * (b[j + 1] - b[j]);
      const double d = (pa - pb).norm();
      if (d < best_d - 1e-15) {
        best_d = d;
        best = {{i, s, pa}, {j, t, pb}};
      }
    }
  return best;
}

// The part of `line` from `from` to `to` (from before to in the line's order).
Polyline sub_line(const Polyline& line, const LinePoint& from, const LinePoint& to) {
  Polyline out{from.point};
  for (std::size_t k = from.segment + 1; k <= to.segment; ++k)
    if ((line[k] - out.back()).norm() > 1e-12) out.push_back(line[k]);
  if ((to.point - out.back()).norm() > 1e-12 || out.size() == 1) out.push_back(to.point);
  return out;
}

}  // namespace

Loop two_hand_loop(const GripperModel& model, const GripperPose& a, const GripperPose& b) {
  Polyline ta = hand_outline(model, a), tb = hand_outline(model, b);
  const std::size_t ma = split_at_middle(ta), mb = split_at_middle(tb);
  const std::size_t na = ta.size() - 1, nb = tb.size() - 1;
  // Arm 0 of a hand runs from its first point to its middle, arm 1 from the middle to its end.
  // Pair A's arms with B's arms both ways; keep the pairing whose longer gap is shorter.
  const auto a0b0 = closest_between(ta, 0, ma, tb, 0, mb);
  const auto a1b1 = closest_between(ta, ma, na, tb, mb, nb);
  const auto a0b1 = closest_between(ta, 0, ma, tb, mb, nb);
  const auto a1b0 = closest_between(ta, ma, na, tb, 0, mb);
  auto length = [](const std::pair<LinePoint, LinePoint>& p) {
    return (p.first.point - p.second.point).norm();
  };
  const bool straight =
      std::max(length(a0b0), length(a1b1)) <= std::max(length(a0b1), length(a1b0));
  const auto& first = straight ? a0b0 : a0b1;   // joins A's arm 0 to B
  const auto& second = straight ? a1b1 : a1b0;  // joins A's arm 1 to B
  Polyline tool_a = sub_line(ta, first.first, second.first);
  // Tool B runs from the point joined to A's arm 1 to the point joined to A's arm 0.
  Polyline tool_b = straight ? sub_line(tb, first.second, second.second)
                             : sub_line(tb, second.second, first.second);
  if (straight) std::reverse(tool_b.begin(), tool_b.end());
  return Loop{{tool_a, tool_b}};
}

double closed_loop_diameter(const GripperModel& model) {
  GripperPose closed;
  closed.phi = model.phi_min;
  double diameter = 0;
  const Polyline curve = caging_loop(model, closed).tools.front();
  for (const Vec3& a : curve)
    for (const Vec3& b : curve) diameter = std::max(diameter, (a - b).norm());
  return diameter;
}

}  // namespace cagebench
