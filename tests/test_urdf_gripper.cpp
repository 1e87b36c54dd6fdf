// Grippers described in URDF with an annotation file (robots/urdf_gripper.hpp): the PR2 read
// from its URDF is the same model as robots/pr2_gripper.json (link frames, boxes and loops to
// 1e-9 at several finger angles, and synth gives the same JSON seed for seed); the parallel-jaw
// gripper (sliding fingers) and the three-finger hand load, their loops have the shapes their
// URDFs give, and each cages the dumbbell's bar with a cage the certificate confirms from
// scratch; collision meshes, cylinders and spheres become their bounding boxes; bad URDFs and
// annotations exit 2 with one line naming the file and the element.

#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/certificate/certificate.hpp"
#include "cagebench/render/render.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/robots/urdf_gripper.hpp"
#include "cagebench/sim/world.hpp"
#include "cagebench/tests/cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <regex>
#include <string>

namespace cagebench {
namespace {

using cagebench::testing::fresh_temp_dir;
using cagebench::testing::run_cagebench;
using cagebench::testing::shell_quote;

std::string robots(const std::string& file) {
  return std::string(CAGEBENCH_SOURCE_DIR) + "/robots/" + file;
}

const GripperModel& pr2_json() {
  static const GripperModel model = load_gripper(robots("pr2_gripper.json"));
  return model;
}
const GripperModel& pr2_urdf() {
  static const GripperModel model = load_gripper(robots("pr2_gripper.urdf.json"));
  return model;
}
const GripperModel& parallel_jaw() {
  static const GripperModel model = load_gripper(robots("parallel_jaw.urdf.json"));
  return model;
}
const GripperModel& three_finger() {
  static const GripperModel model = load_gripper(robots("three_finger.urdf.json"));
  return model;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void expect_near(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const std::string& what) {
  EXPECT_LE((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 1e-9) << what;
}

TEST(UrdfGripper, Pr2FromUrdfHasTheSameLinksFramesAndBoxesAsTheJsonDescription) {
  const GripperModel& a = pr2_json();
  const GripperModel& b = pr2_urdf();
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.base_link, a.base_link);
  EXPECT_EQ(b.finger_angle_joint, a.finger_angle_joint);
  EXPECT_EQ(b.phi_min, a.phi_min);
  EXPECT_EQ(b.phi_max, a.phi_max);
  EXPECT_EQ(b.gap.model, GapModel::kTransmission);
  ASSERT_EQ(b.joints.size(), a.joints.size());
  for (std::size_t i = 0; i < a.joints.size(); ++i) {
    EXPECT_EQ(b.joints[i].name, a.joints[i].name);
    EXPECT_EQ(b.joints[i].type, JointType::kRevolute);
    EXPECT_EQ(b.joints[i].multiplier, a.joints[i].multiplier);
    EXPECT_EQ(b.joints[i].offset, a.joints[i].offset);
  }
  expect_near(b.tool_frame, a.tool_frame, "tool frame");
  EXPECT_EQ(b.ignored_self_pairs, a.ignored_self_pairs);
  EXPECT_NEAR(b.max_point_speed, a.max_point_speed, 1e-9);
  EXPECT_NEAR(b.thinnest_box, a.thinnest_box, 1e-9);

  GripperPose pose;
  pose.palm.translation() = Vec3(0.3, -0.2, 0.1);
  pose.palm.linear() = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (double phi : {0.0, 0.05, 0.2, 0.274, 0.4, 0.548}) {
    pose.phi = phi;
    const auto fa = link_frames(a, phi), fb = link_frames(b, phi);
    ASSERT_EQ(fb.size(), fa.size());
    for (const auto& [link, frame] : fa) {
      ASSERT_TRUE(fb.count(link)) << link;
      expect_near(fb.at(link), frame, link + " at phi " + std::to_string(phi));
    }
    const auto ba = link_boxes(a, pose), bb = link_boxes(b, pose);
    ASSERT_EQ(bb.size(), ba.size());
    for (std::size_t i = 0; i < ba.size(); ++i) {
      EXPECT_EQ(bb[i].link, ba[i].link);
      EXPECT_EQ(bb[i].part, ba[i].part);
      EXPECT_LE((bb[i].box.center - ba[i].box.center).norm(), 1e-9) << ba[i].part;
      EXPECT_LE((bb[i].box.rotation - ba[i].box.rotation).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LE((bb[i].box.half_extents - ba[i].box.half_extents).norm(), 1e-9);
    }
    const Loop la = caging_loop(a, pose), lb = caging_loop(b, pose);
    ASSERT_EQ(lb.tools.front().size(), la.tools.front().size());
    for (std::size_t i = 0; i < la.tools.front().size(); ++i)
      EXPECT_LE((lb.tools.front()[i] - la.tools.front()[i]).norm(), 1e-9);
    EXPECT_NEAR(gap(b, phi), gap(a, phi), 1e-12);
    EXPECT_NEAR(pad_gap(b, phi), pad_gap(a, phi), 1e-9);
    EXPECT_LE((window_point(b, pose) - window_point(a, pose)).norm(), 1e-9);
  }
}

// The synthesis JSON without its timings (the only numbers that differ from run to run).
nlohmann::json without_timings(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& key = it.key();
      if (key.size() > 3 && key.compare(key.size() - 3, 3, "_ms") == 0) continue;
      out[key] = without_timings(it.value());
    }
    return out;
  }
  if (j.is_array())
    for (auto& e : j) e = without_timings(e);
  return j;
}

TEST(UrdfGripper, SynthGivesTheSameResultWithEitherPr2Description) {
  for (const std::string scene : {"dumbbell --seed 7", "dumbbell", "bear_synth"}) {
    const std::string path =
        std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/" + scene.substr(0, scene.find(' ')) +
        ".json" + (scene.find(' ') == std::string::npos ? "" : scene.substr(scene.find(' ')));
    const auto json_run = run_cagebench("synth " + path + " --json", 300);
    const auto urdf_run = run_cagebench(
        "synth " + path + " --gripper " + shell_quote(robots("pr2_gripper.urdf.json")) + " --json",
        300);
    ASSERT_EQ(json_run.exit_code, 0) << json_run.err;
    ASSERT_EQ(urdf_run.exit_code, 0) << urdf_run.err;
    const nlohmann::json a = nlohmann::json::parse(json_run.out);
    const nlohmann::json b = nlohmann::json::parse(urdf_run.out);
    EXPECT_TRUE(a["caged"].get<bool>()) << scene;
    EXPECT_EQ(without_timings(b).dump(), without_timings(a).dump()) << scene;
  }
}

TEST(UrdfGripper, ParallelJawSlidesItsFingersAndItsGapIsTheirTravelTwice) {
  const GripperModel& m = parallel_jaw();
  EXPECT_EQ(m.gap.model, GapModel::kPadDistance);
  ASSERT_EQ(m.joints.size(), 2u);
  for (const GripperJoint& j : m.joints) EXPECT_EQ(j.type, JointType::kPrismatic);
  EXPECT_EQ(m.phi_min, 0);
  EXPECT_EQ(m.phi_max, 0.05);
  EXPECT_NEAR(m.gap.usable_max, 0.1, 1e-12);
  EXPECT_NEAR(m.max_point_speed, 1, 1e-6);  // a sliding finger moves 1 m per metre of travel
  for (double phi : {0.0, 0.01, 0.025, 0.05}) {
    EXPECT_NEAR(gap(m, phi), 2 * phi, 1e-12);
    EXPECT_NEAR(phi_for_gap(m, 2 * phi), phi, 1e-12);
    const GripperPose pose{Eigen::Isometry3d::Identity(), phi};
    const Polyline loop = caging_loop(m, pose).tools.front();
    // From the left pad's back inner corner along the finger to the palm face and back out.
    EXPECT_LE((loop.front() - Vec3(0.22, phi, 0)).norm(), 1e-12);
    EXPECT_LE((loop.back() - Vec3(0.22, -phi, 0)).norm(), 1e-12);
    double depth_min = 1, depth_max = 0;
    for (const Vec3& p : loop) {
      depth_min = std::min(depth_min, p.x());
      depth_max = std::max(depth_max, p.x());
      EXPECT_LE(std::abs(p.y()), 0.01 + phi + 1e-12);
    }
    EXPECT_NEAR(depth_min, 0.08, 1e-12);  // the palm's front face
    EXPECT_NEAR(depth_max, 0.22, 1e-12);  // the pads' back faces: a window 14 cm deep
  }
}

TEST(UrdfGripper, ThreeFingerLoopRunsAroundTheMiddleFinger) {
  const GripperModel& m = three_finger();
  ASSERT_EQ(m.links.size(), 6u);
  EXPECT_EQ(m.links[1].name, "l_proximal");  // breadth first in the annotation's finger order
  EXPECT_EQ(m.links[2].name, "middle_finger");
  EXPECT_EQ(m.links[3].name, "r_proximal");
  EXPECT_LT(gap(m, m.phi_min), 1e-3);  // closed, the fingertips (almost) meet
  EXPECT_GT(gap(m, m.phi_max), 0.07);
  for (double phi : {0.0, 0.25, 0.5}) {
    const Polyline loop = caging_loop(m, {Eigen::Isometry3d::Identity(), phi}).tools.front();
    // The middle finger's tip corners (0.09, +-0.008) are on the loop.
    for (const double y : {-0.008, 0.008}) {
      double nearest = 1;
      for (const Vec3& p : loop) nearest = std::min(nearest, (p - Vec3(0.09, y, 0)).norm());
      EXPECT_LT(nearest, 1e-9) << "phi " << phi;
    }
  }
}

// The dumbbell scene caged by `model`; the cage's loop is read off the hand again and certified
// from scratch, and the hand penetrates the object by at most 1 mm.
void expect_certified_dumbbell_cage(const GripperModel& model) {
  const Scene scene = load_scene(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/dumbbell.json");
  const SurfaceMesh mesh = scene_object_mesh(scene);
  SceneSynthesisOptions options;
  options.tries_per_edge = 10;
  const SceneSynthesis s = synthesize_scene(scene, mesh, model, options);
  ASSERT_TRUE(s.synthesis.result.caged) << model.name;
  ASSERT_EQ(s.synthesis.result.poses.size(), 1u);
  const GripperPose& pose = s.synthesis.result.poses.front();
  const Loop loop = caging_loop(model, pose);
  const Neck* neck = std::get_if<Neck>(s.feature());
  ASSERT_NE(neck, nullptr);
  CertificateOptions certificate_options;
  certificate_options.reach_tolerance = 0.05 * neck->d;
  const Certificate c = verify_neck(mesh, loop, *neck, certificate_options);
  EXPECT_EQ(c.verdict, Verdict::kCaged) << model.name;
  EXPECT_LT(c.gap_reach, c.epsilon);
  GripperWorld world(mesh, model);
  EXPECT_LE(penetration_depth(world, pose), 1e-3) << model.name;
  // The same seed gives the same cage.
  const SceneSynthesis again = synthesize_scene(scene, mesh, model, options);
  ASSERT_TRUE(again.synthesis.result.caged);
  EXPECT_EQ(again.synthesis.result.poses.front().palm.matrix(), pose.palm.matrix());
  EXPECT_EQ(again.synthesis.result.poses.front().phi, pose.phi);
}

TEST(UrdfGripper, ParallelJawCagesTheDumbbell) {
  expect_certified_dumbbell_cage(parallel_jaw());
}

TEST(UrdfGripper, ThreeFingerHandCagesTheDumbbell) {
  expect_certified_dumbbell_cage(three_finger());
}

TEST(UrdfGripper, ScenesAndTheCommandsTakeAnAnnotationFile) {
  const std::string dir = fresh_temp_dir("urdf_scene");
  const std::string scene = dir + "/jaw.json";
  write_text(scene, R"({"name": "jaw", "object": {"recipe": "dumbbell", "params": {"R": 0.05,
    "r": 0.008, "L": 0.1}}, "grippers": [{"kind": "file", "description": ")" +
                        robots("parallel_jaw.urdf.json") +
                        R"(", "hands": 1}], "features": {"find": ["necks"]}, "seed": 1})");
  const auto synth = run_cagebench("synth " + shell_quote(scene) + " --json", 300);
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  const nlohmann::json j = nlohmann::json::parse(synth.out);
  EXPECT_TRUE(j["caged"].get<bool>());
  EXPECT_EQ(j["gripper"], "parallel_jaw") << synth.out.substr(0, 400);

  const auto shown = run_cagebench("gripper " + shell_quote(robots("three_finger.urdf.json")) +
                                   " --phi 0.2 --json");
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  const nlohmann::json g = nlohmann::json::parse(shown.out);
  EXPECT_EQ(g["gripper"], "three_finger");
  EXPECT_EQ(g["gap_model"], "pad_distance");
  EXPECT_EQ(g["joint_types"]["middle_joint"], "fixed");
  EXPECT_EQ(g["boxes"].size(), 6u);

  const auto image = run_cagebench(
      "render " + shell_quote(scene) + " --grippers --out " + shell_quote(dir + "/jaw.png"), 300);
  ASSERT_EQ(image.exit_code, 0) << image.err;
  EXPECT_GT(std::filesystem::file_size(dir + "/jaw.png"), 10000u);

  write_text(dir + "/missing.json",
             R"({"name": "m", "object": {"recipe": "dumbbell"}, "grippers": [{"kind": "file",
             "description": "nowhere.urdf.json"}]})");
  const auto missing = run_cagebench("synth " + shell_quote(dir + "/missing.json"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("grippers[0].description"), std::string::npos) << missing.err;
}

TEST(UrdfGripper, MeshCylinderAndSphereBecomeTheirBoundingBoxes) {
  const std::string dir = fresh_temp_dir("urdf_shapes");
  std::filesystem::copy_file(robots("meshes/pr2/gripper_palm.stl"), dir + "/palm.stl");
  std::string urdf = read_text(robots("parallel_jaw.urdf"));
  // The palm's collision: the PR2 palm's collision mesh, a cylinder along x and a sphere.
  const std::string palm_box = R"(<collision name="body">
      <origin xyz="0.04 0 0"/>
      <geometry><box size="0.08 0.15 0.04"/></geometry>
    </collision>)";
  const auto at = urdf.find(palm_box);
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, palm_box.size(), R"(<collision name="body">
      <origin xyz="0.04 0 0"/>
      <geometry><box size="0.08 0.15 0.04"/></geometry>
    </collision>
    <collision name="shell">
      <origin xyz="-0.05 0 0"/>
      <geometry><mesh filename="palm.stl" scale="1 1 1"/></geometry>
    </collision>
    <collision name="rod">
      <origin xyz="0.02 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.01" length="0.06"/></geometry>
    </collision>
    <collision name="knob">
      <origin xyz="0.01 0.02 0.03"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>)");
  write_text(dir + "/jaw.urdf", urdf);
  std::string annotation = read_text(robots("parallel_jaw.urdf.json"));
  annotation.replace(annotation.find("\"parallel_jaw.urdf\""), 19, "\"jaw.urdf\"");
  write_text(dir + "/jaw.json", annotation);
  const GripperModel m = load_gripper(dir + "/jaw.json");
  ASSERT_EQ(m.links.front().boxes.size(), 4u);
  const BoxPart& shell = m.links.front().boxes[1];
  // The STL's bounds (robots/meshes/pr2): (0.02945, -0.05027, -0.02423) .. (0.12540, 0.05064,
  // 0.02424), moved by the origin.
  EXPECT_NEAR(shell.center.x(), -0.05 + 0.5 * (0.02945 + 0.12540), 1e-5);
  EXPECT_NEAR(shell.center.y(), 0.5 * (-0.05027 + 0.05064), 1e-5);
  EXPECT_NEAR(shell.half_extents.x(), 0.5 * (0.12540 - 0.02945), 1e-5);
  EXPECT_NEAR(shell.half_extents.y(), 0.5 * (0.05064 + 0.05027), 1e-5);
  EXPECT_NEAR(shell.half_extents.z(), 0.5 * (0.02424 + 0.02423), 1e-5);
  const BoxPart& rod = m.links.front().boxes[2];  // turned to lie along x
  EXPECT_LE((rod.half_extents - Vec3(0.03, 0.01, 0.01)).norm(), 1e-12);
  EXPECT_LE((rod.center - Vec3(0.02, 0, 0)).norm(), 1e-12);
  const BoxPart& knob = m.links.front().boxes[3];
  EXPECT_LE((knob.half_extents - Vec3::Constant(0.005)).norm(), 1e-12);
  EXPECT_LE((knob.center - Vec3(0.01, 0.02, 0.03)).norm(), 1e-12);

  // A shape turned by 45 degrees cannot be a box of the link frame.
  const std::string turned = std::regex_replace(urdf, std::regex("rpy=\"0 1.5707963267948966 0\""),
                                                "rpy=\"0 0 0.7853981633974483\"");
  write_text(dir + "/jaw.urdf", turned);
  const auto refused = run_cagebench("gripper " + shell_quote(dir + "/jaw.json"));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("link palm: collision rod"), std::string::npos) << refused.err;
}

TEST(UrdfGripper, VisualMeshesAreReadInTheirLinkFramesAndDrawTheHand) {
  EXPECT_TRUE(load_gripper_visuals(robots("pr2_gripper.json")).empty());
  const std::vector<LinkMesh> pr2 = load_gripper_visuals(robots("pr2_gripper.urdf.json"));
  ASSERT_EQ(pr2.size(), 5u);  // one collision mesh of the PR2 per link
  auto bounds = [](const SurfaceMesh& m) {
    Box b{Vec3::Constant(1e9), Vec3::Constant(-1e9)};
    for (const Vec3& v : m.vertices) {
      b.min = b.min.cwiseMin(v);
      b.max = b.max.cwiseMax(v);
    }
    return b;
  };
  EXPECT_EQ(pr2[0].link, "palm");
  const Box palm = bounds(pr2[0].mesh);  // robots/meshes/pr2/README.md
  EXPECT_LE((palm.min - Vec3(0.02945, -0.05027, -0.02423)).norm(), 1e-4);
  EXPECT_LE((palm.max - Vec3(0.12540, 0.05064, 0.02424)).norm(), 1e-4);
  // The right finger is the left finger's mesh turned by pi about x: y and z mirrored.
  ASSERT_EQ(pr2[1].link, "l_finger");
  ASSERT_EQ(pr2[2].link, "r_finger");
  const Box left = bounds(pr2[1].mesh), right = bounds(pr2[2].mesh);
  EXPECT_NEAR(right.min.y(), -left.max.y(), 1e-9);
  EXPECT_NEAR(right.max.z(), -left.min.z(), 1e-9);
  EXPECT_NEAR(right.max.x(), left.max.x(), 1e-9);

  GripperPose pose;
  pose.palm.translation() = Vec3(1, 2, 3);
  pose.phi = 0.3;
  render::RenderScene with_meshes, with_boxes;
  render::add_gripper(with_meshes, pr2_urdf(), pose, pr2);
  render::add_gripper(with_boxes, pr2_json(), pose,
                      load_gripper_visuals(robots("pr2_gripper.json")));
  EXPECT_TRUE(with_meshes.boxes.empty());
  ASSERT_EQ(with_meshes.meshes.size(), 5u);
  EXPECT_EQ(with_boxes.boxes.size(), 13u);
  // Each mesh is placed by its link's frame at the pose.
  const auto frames = link_frames(pr2_urdf(), pose.phi);
  for (std::size_t i = 0; i < pr2.size(); ++i)
    EXPECT_LE((with_meshes.meshes[i].mesh.vertices[0] -
               pose.palm * frames.at(pr2[i].link) * pr2[i].mesh.vertices[0])
                  .norm(),
              1e-12);

  // The parallel-jaw gripper's visuals are boxes: 12 triangles each.
  const std::vector<LinkMesh> jaw = load_gripper_visuals(robots("parallel_jaw.urdf.json"));
  ASSERT_EQ(jaw.size(), 3u);
  for (const LinkMesh& piece : jaw) EXPECT_EQ(piece.mesh.faces.size(), 12u);
  const Box jaw_palm = bounds(jaw[0].mesh);
  EXPECT_LE((jaw_palm.min - Vec3(0, -0.075, -0.02)).norm(), 1e-12);
  EXPECT_LE((jaw_palm.max - Vec3(0.08, 0.075, 0.02)).norm(), 1e-12);
}

// Runs `gripper FILE` and expects exit 2 with one line naming `file_name` and `element`.
void expect_refused(const std::string& file, const std::string& file_name,
                    const std::string& element) {
  const auto r = run_cagebench("gripper " + shell_quote(file));
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(file_name), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(element), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(UrdfGripper, BadUrdfsAndAnnotationsAreRefusedNamingTheFileAndTheElement) {
  const std::string dir = fresh_temp_dir("urdf_bad");
  const std::string urdf = read_text(robots("three_finger.urdf"));
  const std::string annotation = read_text(robots("three_finger.urdf.json"));
  auto annotate = [&](const std::string& name, std::string text, const std::string& urdf_name) {
    text.replace(text.find("\"three_finger.urdf\""), 19, "\"" + urdf_name + "\"");
    write_text(dir + "/" + name, text);
    return dir + "/" + name;
  };

  // A URDF whose joint names a link that is not there.
  std::string no_link = urdf;
  const auto start = no_link.find("  <link name=\"r_distal\">");
  no_link.erase(start, no_link.find("</link>", start) + 8 - start);
  write_text(dir + "/no_link.urdf", no_link);
  expect_refused(annotate("no_link.json", annotation, "no_link.urdf"), "no_link.urdf",
                 "link [r_distal]");

  // A finger chain that starts at the proximal link, not at the palm.
  std::string detached = annotation;
  detached.replace(detached.find("[\"l_proximal_joint\", \"l_distal_joint\"]"), 38,
                   "[\"l_distal_joint\"]");
  write_text(dir + "/ok.urdf", urdf);
  expect_refused(annotate("detached.json", detached, "ok.urdf"), "detached.json",
                 "fingers[0].joints[0]: joint l_distal_joint starts at link l_proximal, not at "
                 "the palm link palm");

  // An annotation naming no finger, or without the key.
  const auto fingers_at = annotation.find("\"fingers\": [");
  const auto fingers_end = annotation.find("  ],", fingers_at) + 4;
  std::string none = annotation;
  none.replace(fingers_at, fingers_end - fingers_at, "\"fingers\": [],");
  expect_refused(annotate("none.json", none, "ok.urdf"), "none.json",
                 "fingers: expected at least one finger chain");
  std::string absent = annotation;
  absent.erase(fingers_at, fingers_end - fingers_at);
  expect_refused(annotate("absent.json", absent, "ok.urdf"), "absent.json", "fingers: missing");

  // A palm link, a closing joint or a pad collision the URDF does not have.
  std::string palm = annotation;
  palm.replace(palm.find("\"palm_link\": \"palm\""), 19, "\"palm_link\": \"hand\"");
  expect_refused(annotate("palm.json", palm, "ok.urdf"), "palm.json",
                 "palm_link: no link named hand");
  std::string pad = annotation;
  pad.replace(pad.find("\"collision\": \"pad\""), 18, "\"collision\": \"tip\"");
  expect_refused(annotate("pad.json", pad, "ok.urdf"), "pad.json",
                 "caging_loop.pad_corners[0]: no collision named tip in link l_distal");

  // A moving joint left out of every chain, and a URDF that is not XML.
  std::string unchained = annotation;
  unchained.replace(unchained.find("\"l_proximal_joint\", \"l_distal_joint\""), 36,
                    "\"l_proximal_joint\"");
  expect_refused(annotate("unchained.json", unchained, "ok.urdf"), "unchained.json",
                 "joint l_distal_joint");
  write_text(dir + "/broken.urdf", "<robot name=\"x\"><link name=\"a\">");
  expect_refused(annotate("broken.json", annotation, "broken.urdf"), "broken.urdf", "");
}

}  // namespace
}  // namespace cagebench
