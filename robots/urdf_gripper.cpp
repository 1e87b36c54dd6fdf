#include "cagebench/robots/urdf_gripper.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/base/input_file.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/base/json_read.hpp"
#include "cagebench/geometry/json_points.hpp"
#include "cagebench/mesh/io.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

namespace cagebench {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "cagebench-gripper-urdf-1";

// Collects what the URDF parser reports while it parses, instead of printing it.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty())
      first_error = text;
  }
  std::string first_error;
};

// The first sentence of a parser message, on one line.
std::string first_sentence(std::string text) {
  for (const char* prefix : {"Failed to build tree: ", "Failed to find root link: "})
    if (text.rfind(prefix, 0) == 0) text = text.substr(std::string(prefix).size());
  if (const auto end = text.find(".  "); end != std::string::npos) text = text.substr(0, end);
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && (text.back() == ' ' || text.back() == '.')) text.pop_back();
  return text.empty() ? "not a valid URDF" : text;
}

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& path) {
  regular_file_size(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  static std::mutex parser_mutex;  // the parser's log handler is global
  const std::lock_guard lock(parser_mutex);
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text.str());
  } catch (const std::exception& e) {
    if (handler.first_error.empty()) handler.first_error = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) throw InputError(path + ": " + first_sentence(handler.first_error));
  return model;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Vec3(pose.position.x, pose.position.y, pose.position.z);
  t.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return t;
}

// `r` rounded to a signed permutation matrix, or false when it is not one within 1e-9.
bool axis_permutation(const Eigen::Matrix3d& r, Eigen::Matrix3d& exact) {
  exact = r.array().round().matrix();
  if ((r - exact).cwiseAbs().maxCoeff() > 1e-9) return false;
  return std::abs(std::abs(exact.determinant()) - 1) < 1e-12 &&
         exact.cwiseAbs().rowwise().sum().isApprox(Vec3::Ones());
}

// A mesh file name of a URDF, resolved against the URDF's folder.
std::string mesh_path(const std::string& filename, const std::filesystem::path& urdf_dir,
                      const std::string& element) {
  std::string name = filename;
  if (name.rfind("package://", 0) == 0)
    throw InputError(element + ": " + filename +
                     ": package:// names need a ROS package path; give the file relative to the "
                     "URDF");
  if (name.rfind("file://", 0) == 0) name = name.substr(7);
  const std::filesystem::path p(name);
  return (p.is_absolute() ? p : urdf_dir / p).string();
}

// The centre and half extents of a collision shape in its own frame.
void shape_box(const urdf::Geometry& geometry, const std::filesystem::path& urdf_dir,
               const std::string& element, Vec3& centre, Vec3& half) {
  centre = Vec3::Zero();
  half = Vec3::Zero();
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& d = static_cast<const urdf::Box&>(geometry).dim;
      half = 0.5 * Vec3(d.x, d.y, d.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(geometry);
      half = Vec3(c.radius, c.radius, 0.5 * c.length);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const double r = static_cast<const urdf::Sphere&>(geometry).radius;
      half = Vec3(r, r, r);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(geometry);
      const SurfaceMesh mesh = read_mesh(mesh_path(m.filename, urdf_dir, element));
      const Vec3 scale(m.scale.x, m.scale.y, m.scale.z);
      Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      for (const Vec3& v : mesh.vertices) {
        lo = lo.cwiseMin(v.cwiseProduct(scale));
        hi = hi.cwiseMax(v.cwiseProduct(scale));
      }
      centre = 0.5 * (lo + hi);
      half = 0.5 * (hi - lo);
      break;
    }
  }
  if (!(half.minCoeff() > 0) || !half.allFinite())
    throw InputError(element + ": expected a shape of positive size");
}

// The boxes of one URDF link, in its frame.
std::vector<BoxPart> link_parts(const urdf::Link& link, const std::string& urdf_path) {
  const std::filesystem::path urdf_dir = std::filesystem::path(urdf_path).parent_path();
  std::vector<BoxPart> parts;
  std::set<std::string> names;
  for (std::size_t i = 0; i < link.collision_array.size(); ++i) {
    const urdf::Collision& c = *link.collision_array[i];
    BoxPart part;
    part.name = c.name.empty() ? "collision" + std::to_string(i) : c.name;
    const std::string element = urdf_path + ": link " + link.name + ": collision " + part.name;
    if (!names.insert(part.name).second) throw InputError(element + ": duplicate name");
    if (!c.geometry) throw InputError(element + ": no geometry");
    Vec3 centre, half;
    shape_box(*c.geometry, urdf_dir, element, centre, half);
    const Eigen::Isometry3d origin = to_isometry(c.origin);
    Eigen::Matrix3d turn;
    if (!axis_permutation(origin.linear(), turn))
      throw InputError(element +
                       ": origin turns the shape by an angle that is not a multiple of 90 "
                       "degrees about the link's axes (boxes are aligned with the link frame)");
    part.center = turn * centre + origin.translation();
    part.half_extents = turn.cwiseAbs() * half;
    parts.push_back(part);
  }
  return parts;
}

struct ChainJoint {
  std::string name;
  std::optional<double> multiplier, offset;
  std::string element;  // the annotation field that names it
};

// A closed triangle mesh of a primitive shape centred at its frame's origin.
SurfaceMesh primitive_mesh(const urdf::Geometry& geometry) {
  SurfaceMesh m;
  auto quad = [&](int a, int b, int c, int d) {
    m.faces.push_back({a, b, c});
    m.faces.push_back({a, c, d});
  };
  if (geometry.type == urdf::Geometry::BOX) {
    const auto& d = static_cast<const urdf::Box&>(geometry).dim;
    const Vec3 h = 0.5 * Vec3(d.x, d.y, d.z);
    for (int c = 0; c < 8; ++c)
      m.vertices.emplace_back(c & 1 ? h.x() : -h.x(), c & 2 ? h.y() : -h.y(),
                              c & 4 ? h.z() : -h.z());
    quad(1, 3, 7, 5);
    quad(0, 4, 6, 2);
    quad(2, 6, 7, 3);
    quad(0, 1, 5, 4);
    quad(4, 5, 7, 6);
    quad(0, 2, 3, 1);
  } else if (geometry.type == urdf::Geometry::CYLINDER) {
    const auto& c = static_cast<const urdf::Cylinder&>(geometry);
    const int n = 32;
    for (int i = 0; i < n; ++i)
      for (const double z : {-0.5 * c.length, 0.5 * c.length})
        m.vertices.emplace_back(c.radius * std::cos(2 * M_PI * i / n),
                                c.radius * std::sin(2 * M_PI * i / n), z);
    m.vertices.emplace_back(0, 0, -0.5 * c.length);
    m.vertices.emplace_back(0, 0, 0.5 * c.length);
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      quad(2 * i, 2 * j, 2 * j + 1, 2 * i + 1);
      m.faces.push_back({2 * n, 2 * j, 2 * i});
      m.faces.push_back({2 * n + 1, 2 * i + 1, 2 * j + 1});
    }
  } else if (geometry.type == urdf::Geometry::SPHERE) {
    const double r = static_cast<const urdf::Sphere&>(geometry).radius;
    const int rings = 16, sides = 32;
    for (int i = 0; i <= rings; ++i)
      for (int k = 0; k < sides; ++k) {
        const double t = M_PI * i / rings, p = 2 * M_PI * k / sides;
        m.vertices.emplace_back(r * std::sin(t) * std::cos(p), r * std::sin(t) * std::sin(p),
                                r * std::cos(t));
      }
    for (int i = 0; i < rings; ++i)
      for (int k = 0; k < sides; ++k) {
        const int k1 = (k + 1) % sides;
        quad(i * sides + k, (i + 1) * sides + k, (i + 1) * sides + k1, i * sides + k1);
      }
  }
  return m;
}

}  // namespace

std::vector<LinkMesh> load_gripper_visuals(const std::string& path) {
  const json document = read_json_file(path);
  if (!is_urdf_annotation(document)) return {};
  const GripperModel model = gripper_from_annotation(document, path);
  const JsonField a(document, path);
  const std::filesystem::path urdf_name(a.member("urdf").non_empty_string());
  const std::string urdf_path =
      (urdf_name.is_absolute() ? urdf_name : std::filesystem::path(path).parent_path() / urdf_name)
          .string();
  const urdf::ModelInterfaceSharedPtr urdf = parse_urdf(urdf_path);
  const std::filesystem::path urdf_dir = std::filesystem::path(urdf_path).parent_path();
  std::vector<LinkMesh> visuals;
  for (const GripperLink& link : model.links) {
    const urdf::LinkConstSharedPtr l = urdf->getLink(link.name);
    for (std::size_t i = 0; i < l->visual_array.size(); ++i) {
      const urdf::Visual& v = *l->visual_array[i];
      const std::string element =
          urdf_path + ": link " + link.name + ": visual " + std::to_string(i);
      if (!v.geometry) throw InputError(element + ": no geometry");
      LinkMesh piece;
      piece.link = link.name;
      if (v.geometry->type == urdf::Geometry::MESH) {
        const auto& m = static_cast<const urdf::Mesh&>(*v.geometry);
        piece.mesh = read_mesh(mesh_path(m.filename, urdf_dir, element));
        for (Vec3& p : piece.mesh.vertices)
          p = p.cwiseProduct(Vec3(m.scale.x, m.scale.y, m.scale.z));
      } else {
        piece.mesh = primitive_mesh(*v.geometry);
      }
      const Eigen::Isometry3d origin = to_isometry(v.origin);
      for (Vec3& p : piece.mesh.vertices) p = origin * p;
      visuals.push_back(std::move(piece));
    }
  }
  return visuals;
}

bool is_urdf_annotation(const json& document) {
  return document.is_object() && document.contains("format") && document["format"] == kFormat;
}

GripperModel gripper_from_annotation(const json& document, const std::string& path) {
  const JsonField a(document, path);
  a.require_object({"format", "name", "description", "urdf", "palm_link", "closing", "fingers",
                    "tool_frame", "gap_function", "caging_loop", "ignore_self_collision"});
  const JsonField urdf_field = a.member("urdf");
  const std::filesystem::path urdf_name(urdf_field.non_empty_string());
  const std::string urdf_path =
      (urdf_name.is_absolute() ? urdf_name : std::filesystem::path(path).parent_path() / urdf_name)
          .string();
  const urdf::ModelInterfaceSharedPtr urdf = parse_urdf(urdf_path);
  const std::string urdf_text = " in " + urdf_path;

  GripperModel m;
  m.name = a.has("name") ? a.member("name").non_empty_string() : urdf->getName();
  const JsonField palm_field = a.member("palm_link");
  m.base_link = palm_field.non_empty_string();
  if (!urdf->getLink(m.base_link)) palm_field.fail("no link named " + m.base_link + urdf_text);

  // The closing joint and its range.
  const JsonField closing = a.member("closing");
  closing.require_object({"joint", "range"});
  const JsonField closing_joint_field = closing.member("joint");
  m.finger_angle_joint = closing_joint_field.non_empty_string();
  const urdf::JointConstSharedPtr closing_joint = urdf->getJoint(m.finger_angle_joint);
  if (!closing_joint)
    closing_joint_field.fail("no joint named " + m.finger_angle_joint + urdf_text);
  if (closing_joint->type != urdf::Joint::REVOLUTE &&
      closing_joint->type != urdf::Joint::CONTINUOUS &&
      closing_joint->type != urdf::Joint::PRISMATIC)
    closing_joint_field.fail("joint " + m.finger_angle_joint +
                             " is neither revolute nor prismatic");
  if (const auto range = closing.optional_member("range")) {
    const auto r = range->numbers<2>();
    m.phi_min = r[0];
    m.phi_max = r[1];
    if (!(m.phi_min < m.phi_max)) range->fail("expected [closed, open] with closed < open");
  } else if (closing_joint->limits && closing_joint->type != urdf::Joint::CONTINUOUS &&
             closing_joint->limits->lower < closing_joint->limits->upper) {
    m.phi_min = closing_joint->limits->lower;
    m.phi_max = closing_joint->limits->upper;
  } else {
    closing.fail_at("range", "missing, and joint " + m.finger_angle_joint + urdf_text +
                                 " has no limits to take it from");
  }

  // The finger chains: each a path of joints from the palm outwards.
  const JsonField fingers = a.member("fingers");
  if (!fingers.is_array() || fingers.require_array() == 0)
    fingers.fail("expected at least one finger chain");
  std::vector<std::vector<ChainJoint>> chains;
  std::set<std::string> chained;
  for (const JsonField& finger : fingers.elements()) {
    finger.require_object({"name", "joints"});
    const JsonField joints = finger.member("joints");
    if (!joints.is_array() || joints.require_array() == 0)
      joints.fail("expected at least one joint");
    std::vector<ChainJoint> chain;
    std::string at = m.base_link;
    for (const JsonField& entry : joints.elements()) {
      ChainJoint c;
      c.element = entry.path();
      if (entry.is_string()) {
        c.name = entry.non_empty_string();
      } else {
        entry.require_object({"joint", "multiplier", "offset"});
        c.name = entry.member("joint").non_empty_string();
        if (const auto mult = entry.optional_member("multiplier")) c.multiplier = mult->number();
        if (const auto off = entry.optional_member("offset")) c.offset = off->number();
      }
      const urdf::JointConstSharedPtr joint = urdf->getJoint(c.name);
      if (!joint) entry.fail("no joint named " + c.name + urdf_text);
      if (joint->parent_link_name != at)
        entry.fail("joint " + c.name + " starts at link " + joint->parent_link_name + ", not at " +
                   (at == m.base_link ? "the palm link " + at : "link " + at) +
                   ": the finger chain does not reach the palm");
      if (!chained.insert(c.name).second) entry.fail("joint " + c.name + " is in two chains");
      at = joint->child_link_name;
      chain.push_back(c);
    }
    chains.push_back(chain);
  }
  if (!chained.count(m.finger_angle_joint))
    closing_joint_field.fail("joint " + m.finger_angle_joint + " is in no finger chain");

  // Joints of the chains, breadth first; then the links fixed to them.
  std::vector<std::pair<urdf::JointConstSharedPtr, const ChainJoint*>> ordered;
  for (std::size_t depth = 0;; ++depth) {
    bool any = false;
    for (const auto& chain : chains)
      if (depth < chain.size()) {
        ordered.emplace_back(urdf->getJoint(chain[depth].name), &chain[depth]);
        any = true;
      }
    if (!any) break;
  }
  std::vector<std::string> link_order = {m.base_link};
  for (const auto& [joint, c] : ordered) link_order.push_back(joint->child_link_name);
  for (std::size_t i = 0; i < link_order.size(); ++i) {
    const urdf::LinkConstSharedPtr link = urdf->getLink(link_order[i]);
    for (const urdf::JointSharedPtr& child : link->child_joints) {
      if (chained.count(child->name)) continue;
      if (child->type != urdf::Joint::FIXED)
        fingers.fail("joint " + child->name + urdf_text + " moves but is in no finger chain");
      ordered.emplace_back(child, nullptr);
      link_order.push_back(child->child_link_name);
    }
  }

  for (const std::string& name : link_order) {
    GripperLink link;
    link.name = name;
    link.boxes = link_parts(*urdf->getLink(name), urdf_path);
    m.links.push_back(link);
  }
  // Links fixed on without collision geometry and without links beyond them (frames such as
  // the tool frame) are left out.
  for (bool pruned = true; pruned;) {
    pruned = false;
    for (std::size_t i = 0; i < ordered.size(); ++i) {
      const std::string child = ordered[i].first->child_link_name;
      const auto link = std::find_if(m.links.begin(), m.links.end(),
                                     [&](const GripperLink& l) { return l.name == child; });
      const bool has_children = std::any_of(ordered.begin(), ordered.end(), [&](const auto& o) {
        return o.first->parent_link_name == child;
      });
      if (ordered[i].second || !link->boxes.empty() || has_children) continue;
      m.links.erase(link);
      link_order.erase(std::find(link_order.begin(), link_order.end(), child));
      ordered.erase(ordered.begin() + static_cast<long>(i));
      pruned = true;
      break;
    }
  }

  for (const auto& [joint, c] : ordered) {
    GripperJoint g;
    g.name = joint->name;
    g.parent = joint->parent_link_name;
    g.child = joint->child_link_name;
    g.origin = to_isometry(joint->parent_to_joint_origin_transform);
    const std::string where = c ? c->element : std::string("fingers");
    auto fail = [&](const std::string& problem) -> void {
      throw InputError(path + ": " + where + ": " + problem);
    };
    switch (joint->type) {
      case urdf::Joint::FIXED:
        g.type = JointType::kFixed;
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        g.type = JointType::kRevolute;
        break;
      case urdf::Joint::PRISMATIC:
        g.type = JointType::kPrismatic;
        break;
      default:
        fail("joint " + g.name + urdf_text + " is neither fixed, revolute nor prismatic");
    }
    if (g.type != JointType::kFixed) {
      const Vec3 axis(joint->axis.x, joint->axis.y, joint->axis.z);
      if (!(axis.norm() > 1e-9)) fail("joint " + g.name + urdf_text + " has no axis");
      g.axis = axis.normalized();
      if (g.name == m.finger_angle_joint) {
        g.multiplier = 1;
        g.offset = 0;
      } else if (c && c->multiplier) {
        g.multiplier = *c->multiplier;
        g.offset = c->offset.value_or(0);
      } else if (joint->mimic && joint->mimic->joint_name == m.finger_angle_joint) {
        g.multiplier = joint->mimic->multiplier;
        g.offset = c && c->offset ? *c->offset : joint->mimic->offset;
      } else {
        fail("joint " + g.name + " moves but neither mimics the closing joint " +
             m.finger_angle_joint + urdf_text + " nor gives a multiplier");
      }
      if (joint->limits && joint->type != urdf::Joint::CONTINUOUS)
        for (double phi : {m.phi_min, m.phi_max}) {
          const double q = g.multiplier * phi + g.offset;
          if (q < joint->limits->lower - 1e-9 || q > joint->limits->upper + 1e-9) {
            std::ostringstream s;
            s << "joint " << g.name << " would reach " << q << " at phi = " << phi
              << ", outside its limits [" << joint->limits->lower << ", " << joint->limits->upper
              << "]" << urdf_text;
            fail(s.str());
          }
        }
    }
    m.joints.push_back(g);
  }

  // The tool frame: a link fixed to the palm, or a frame given in the palm frame.
  const JsonField tool = a.member("tool_frame");
  if (tool.has("link")) {
    tool.require_object({"link"});
    const JsonField tool_link = tool.member("link");
    std::string name = tool_link.non_empty_string();
    if (!urdf->getLink(name)) tool_link.fail("no link named " + name + urdf_text);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    while (name != m.base_link) {
      const urdf::LinkConstSharedPtr link = urdf->getLink(name);
      const urdf::JointSharedPtr parent = link->parent_joint;
      if (!parent || parent->type != urdf::Joint::FIXED)
        tool_link.fail("link " + tool_link.string() + " is not fixed to the palm link " +
                       m.base_link);
      t = to_isometry(parent->parent_to_joint_origin_transform) * t;
      name = parent->parent_link_name;
    }
    m.tool_frame = t;
  } else {
    tool.require_object({"xyz", "rpy"});
    m.tool_frame.translation() = read_vec3(tool.member("xyz"));
    if (const auto rpy_field = tool.optional_member("rpy")) {
      const Vec3 rpy = read_vec3(*rpy_field);
      m.tool_frame.linear() =
          (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
           Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
              .toRotationMatrix();
    }
  }

  if (const auto g = a.optional_member("gap_function"))
    m.gap = read_gap_function(*g);
  else
    m.gap.model = GapModel::kPadDistance;

  const JsonField loop = a.member("caging_loop");
  loop.require_object({"pad_corners", "comment"});
  const JsonField corners = loop.member("pad_corners");
  if (!corners.is_array() || corners.require_array() != 2) corners.fail("expected 2 corners");
  for (std::size_t i = 0; i < 2; ++i) {
    const JsonField cf = corners.element(i);
    cf.require_object({"link", "collision", "corner"});
    BoxCorner c;
    c.link = cf.member("link").non_empty_string();
    c.box = cf.member("collision").non_empty_string();
    const auto link = std::find_if(m.links.begin(), m.links.end(),
                                   [&](const GripperLink& l) { return l.name == c.link; });
    if (link == m.links.end()) cf.fail("no link named " + c.link + " in the gripper");
    if (std::none_of(link->boxes.begin(), link->boxes.end(),
                     [&](const BoxPart& b) { return b.name == c.box; }))
      cf.fail("no collision named " + c.box + " in link " + c.link);
    const JsonField signs = cf.member("corner");
    const auto s = signs.numbers<2>();
    if (std::abs(s[0]) != 1 || std::abs(s[1]) != 1) signs.fail("expected signs -1 or 1");
    c.sx = s[0];
    c.sy = s[1];
    m.pad_corners[i] = c;
  }

  std::set<std::string> link_names(link_order.begin(), link_order.end());
  if (const auto pairs = a.optional_member("ignore_self_collision")) {
    if (!pairs->is_array()) pairs->fail("expected an array of link pairs");
    for (const JsonField& pair : pairs->elements()) {
      if (!pair.is_array() || pair.require_array() != 2 || !pair.element(0).is_string() ||
          !pair.element(1).is_string())
        pair.fail("expected [link, link]");
      const std::string first = pair.element(0).string(), second = pair.element(1).string();
      for (const std::string& name : {first, second})
        if (!link_names.count(name)) pair.fail("no link named " + name + " in the gripper");
      m.ignored_self_pairs.emplace_back(first, second);
    }
  } else {
    for (const GripperJoint& joint : m.joints)
      m.ignored_self_pairs.emplace_back(joint.parent, joint.child);  // links joined by a joint
  }

  complete_gripper_model(m, [&](const std::string& element, const std::string& problem) {
    if (element == "caging_loop") loop.fail(problem);
    a.fail_at(element == "links" ? "fingers" : element, problem);
  });
  return m;
}

}  // namespace cagebench
