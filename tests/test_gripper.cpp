// The gripper description: kinematics against the PR2 numbers, the caging loop read off the
// box geometry, and load errors that name the wrong field.

#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/certificate/loop.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/robots/no_caging_loop.hpp"
#include "cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

namespace {

using cagebench::GripperModel;
using cagebench::GripperPose;
using cagebench::Vec3;

const GripperModel& pr2() {
  static const GripperModel model =
      cagebench::load_gripper(std::string(CAGEBENCH_SOURCE_DIR) + "/robots/pr2_gripper.json");
  return model;
}

GripperPose tilted_pose(double phi) {
  GripperPose pose;
  pose.palm =
      Eigen::Translation3d(0.3, -0.2, 0.7) * Eigen::AngleAxisd(0.7, Vec3(1, 2, -0.5).normalized());
  pose.phi = phi;
  return pose;
}

// 0 on the surface of the box, negative inside, positive outside (max over the axes).
double box_signed_offset(const cagebench::OrientedBox& box, const Vec3& p) {
  const Vec3 q = box.rotation.transpose() * (p - box.center);
  return (q.cwiseAbs() - box.half_extents).maxCoeff();
}

TEST(Gripper, GapMatchesTheTransmissionTable) {
  const std::vector<std::pair<double, double>> table = {
      {0.0, 0.0}, {0.1, 0.0178}, {0.3, 0.0531}, {0.5, 0.0858}, {0.548, 0.0931}};
  for (const auto& [phi, expected] : table) {
    EXPECT_NEAR(cagebench::gap(pr2(), phi), expected, 1e-3) << "phi " << phi;
    EXPECT_NEAR(cagebench::phi_for_gap(pr2(), cagebench::gap(pr2(), phi)), phi, 1e-9)
        << "phi " << phi;
  }
  EXPECT_DOUBLE_EQ(pr2().phi_min, 0.0);
  EXPECT_DOUBLE_EQ(pr2().phi_max, 0.548);
  EXPECT_DOUBLE_EQ(cagebench::phi_for_gap(pr2(), 1.0), 0.548);  // clamped to the range
}

TEST(Gripper, TipsFollowTheParallelogramAndStayParallel) {
  for (int i = 0; i <= 10; ++i) {
    const double phi = 0.548 * i / 10;
    const auto frames = cagebench::link_frames(pr2(), phi);
    const Eigen::Isometry3d& left = frames.at("l_finger_tip");
    const Eigen::Isometry3d& right = frames.at("r_finger_tip");
    const double x = 0.07691 + 0.091504 * std::cos(phi + 0.054122);
    const double y = 0.01 + 0.091504 * std::sin(phi + 0.054122);
    EXPECT_NEAR(left.translation().x(), x, 2e-6) << phi;
    EXPECT_NEAR(left.translation().y(), y, 2e-6) << phi;
    EXPECT_NEAR(right.translation().x(), x, 2e-6) << phi;
    EXPECT_NEAR(right.translation().y(), -y, 2e-6) << phi;
    EXPECT_LT((left.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12) << phi;
    EXPECT_LT((right.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12) << phi;
    // The finger links turn by phi, outwards.
    EXPECT_NEAR(
        std::atan2(frames.at("l_finger").linear()(1, 0), frames.at("l_finger").linear()(0, 0)), phi,
        1e-12);
  }
}

TEST(Gripper, PadsTouchWhenClosedAndTheBoxGapTracksTheTransmission) {
  EXPECT_NEAR(cagebench::pad_gap(pr2(), 0.0), 0.0, 1e-9);
  for (int i = 0; i <= 10; ++i) {
    const double phi = 0.548 * i / 10;
    EXPECT_NEAR(cagebench::pad_gap(pr2(), phi), cagebench::gap(pr2(), phi), 1e-3) << phi;
  }
}

TEST(Gripper, LinkBoxesArePlacedInTheWorld) {
  const GripperPose pose = tilted_pose(0.3);
  const auto boxes = cagebench::link_boxes(pr2(), pose);
  ASSERT_EQ(boxes.size(), 13u);
  EXPECT_EQ(boxes.front().link, "palm");
  EXPECT_EQ(boxes.front().part, "core");
  EXPECT_LT((boxes.front().box.center - pose.palm * Vec3(0.07725, 0, 0)).norm(), 1e-12);
  EXPECT_LT((boxes.front().box.rotation - pose.palm.linear()).norm(), 1e-12);
  EXPECT_LT((cagebench::tool_pose(pr2(), pose).translation() - pose.palm * Vec3(0.18, 0, 0)).norm(),
            1e-12);
}

TEST(Gripper, NoSelfCollisionOverTheRangeButFingersOverlapThePalm) {
  for (int i = 0; i <= 20; ++i)
    EXPECT_FALSE(cagebench::self_collision(pr2(), tilted_pose(0.548 * i / 20)));
  // The ignored pairs do overlap: without the list the roots collide with the palm.
  GripperModel strict = pr2();
  strict.ignored_self_pairs.clear();
  EXPECT_TRUE(cagebench::self_collision(strict, tilted_pose(0.3)));
  // Overlap needs more than touching.
  cagebench::LinkBox a{"a", "a", {Vec3::Zero(), Eigen::Matrix3d::Identity(), Vec3(1, 1, 1)}};
  cagebench::LinkBox b = a;
  b.box.center = Vec3(2, 0.5, 0);
  EXPECT_FALSE(cagebench::boxes_overlap(a.box, b.box));
  b.box.center.x() = 1.99;
  EXPECT_TRUE(cagebench::boxes_overlap(a.box, b.box));
  b.box.rotation = Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()).toRotationMatrix();
  b.box.center = Vec3(1 + std::sqrt(2.0) + 1e-6, 0, 0);
  EXPECT_FALSE(cagebench::boxes_overlap(a.box, b.box));
  b.box.center.x() -= 2e-3;
  EXPECT_TRUE(cagebench::boxes_overlap(a.box, b.box));
}

TEST(Gripper, LoopIsOneToolClosedByThePadGap) {
  for (int i = 0; i <= 10; ++i) {
    const double phi = 0.548 * i / 10;
    const cagebench::Loop loop = cagebench::caging_loop(pr2(), tilted_pose(phi));
    ASSERT_EQ(loop.tools.size(), 1u) << phi;
    const cagebench::Polyline& tool = loop.tools.front();
    ASSERT_GE(tool.size(), 5u) << phi;
    const double loop_gap = (tool.front() - tool.back()).norm();
    EXPECT_NEAR(loop_gap, cagebench::pad_gap(pr2(), phi), 1e-9) << phi;
    EXPECT_NEAR(loop_gap, cagebench::gap(pr2(), phi), 1e-3) << phi;
    const nlohmann::json j = cagebench::to_json(loop);
    EXPECT_EQ(j["gaps"].size(), phi > 0 ? 1u : 0u) << phi;
  }
}

TEST(Gripper, LoopRunsAlongTheWindowSurfacesInTheMidPlane) {
  for (int i = 0; i <= 10; ++i) {
    const double phi = 0.548 * i / 10;
    const GripperPose pose = tilted_pose(phi);
    const auto boxes = cagebench::link_boxes(pr2(), pose);
    const cagebench::Polyline tool = cagebench::caging_loop(pr2(), pose).tools.front();
    const Eigen::Isometry3d to_palm = pose.palm.inverse();
    // Sample the tool curve densely: on some box surface, strictly inside none, in z = 0.
    bool touches_palm_face = false;
    for (std::size_t k = 0; k + 1 < tool.size(); ++k)
      for (int s = 0; s <= 8; ++s) {
        const Vec3 p = tool[k] + (tool[k + 1] - tool[k]) * (s / 8.0);
        EXPECT_NEAR((to_palm * p).z(), 0.0, 1e-12);
        double nearest = std::numeric_limits<double>::infinity();
        for (const cagebench::LinkBox& box : boxes) {
          const double off = box_signed_offset(box.box, p);
          EXPECT_GT(off, -1e-9) << "inside " << box.link << "/" << box.part << " at phi " << phi;
          nearest = std::min(nearest, std::abs(off));
        }
        EXPECT_LT(nearest, 1e-9) << "off the surface at phi " << phi;
        if (std::abs((to_palm * p).x() - 0.125) < 1e-9 && std::abs((to_palm * p).y()) < 1e-3)
          touches_palm_face = true;
      }
    EXPECT_TRUE(touches_palm_face) << phi;
    // The closed loop winds once, counter-clockwise about z, around the window point.
    const Vec3 c = to_palm * cagebench::window_point(pr2(), pose);
    double winding = 0;
    for (std::size_t k = 0; k < tool.size(); ++k) {
      const Vec3 a = to_palm * tool[k] - c, b = to_palm * tool[(k + 1) % tool.size()] - c;
      winding += std::atan2(a.x() * b.y() - a.y() * b.x(), a.x() * b.x() + a.y() * b.y());
    }
    EXPECT_NEAR(winding, 2 * M_PI, 1e-9) << phi;
    // The window point is free.
    for (const cagebench::LinkBox& box : boxes)
      EXPECT_GT(box_signed_offset(box.box, cagebench::window_point(pr2(), pose)), 1e-3) << phi;
  }
}

TEST(Gripper, PoseJsonRoundTrips) {
  const GripperPose pose = tilted_pose(0.2);
  const nlohmann::json j = cagebench::pose_to_json(pr2(), pose);
  EXPECT_NEAR(j["gap"].get<double>(), cagebench::gap(pr2(), 0.2), 1e-15);
  const GripperPose back = cagebench::pose_from_json(j, "pose");
  EXPECT_LT((back.palm.matrix() - pose.palm.matrix()).norm(), 1e-15);
  EXPECT_EQ(back.phi, 0.2);
  nlohmann::json q = j;
  q.erase("rotation");
  EXPECT_LT((cagebench::pose_from_json(q, "pose").palm.matrix() - pose.palm.matrix()).norm(),
            1e-12);
  q["quaternion"] = {1, 0};
  try {
    cagebench::pose_from_json(q, "pose");
    ADD_FAILURE() << "no error";
  } catch (const cagebench::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pose: quaternion: expected 4 numbers"), std::string::npos)
        << e.what();
  }
  nlohmann::json skew = j;
  skew["rotation"][0] = {2, 0, 0};
  EXPECT_THROW(cagebench::pose_from_json(skew, "pose"), cagebench::InputError);
}

TEST(Gripper, TwoHandLoopJoinsFacingPads) {
  GripperPose a, b;
  a.phi = b.phi = 0.5;
  // Hand B faces hand A along -x, 0.40 m away: their pads face each other.
  b.palm = Eigen::Translation3d(0.40, 0, 0) * Eigen::AngleAxisd(M_PI, Vec3::UnitZ());
  const cagebench::Loop loop = cagebench::two_hand_loop(pr2(), a, b);
  ASSERT_EQ(loop.tools.size(), 2u);
  const auto& ta = loop.tools[0];
  const auto& tb = loop.tools[1];
  const double gap1 = (tb.front() - ta.back()).norm();
  const double gap2 = (ta.front() - tb.back()).norm();
  EXPECT_EQ(cagebench::to_json(loop)["gaps"].size(), 2u);
  // Each gap joins the pads' front corners on the same side (y of one sign): length = 0.40 - 2 *
  // front x, and the front corner lies a pad length (0.033) ahead of the gap corner.
  const double gap_corner_x = cagebench::caging_loop(pr2(), a).tools.front().front().x();
  const double front_x = ta.front().x();
  EXPECT_NEAR(front_x, gap_corner_x + 0.033, 1e-9);
  EXPECT_NEAR(gap1, 0.40 - 2 * front_x, 1e-9);
  EXPECT_NEAR(gap2, 0.40 - 2 * front_x, 1e-9);
  EXPECT_GT(ta.front().y() * tb.back().y(), 0);
}

TEST(Gripper, TwoHandLoopJoinsCrossingPadsWithoutGap) {
  GripperPose a, b;
  a.phi = b.phi = 0.5;
  // 0.36 m apart the pads' front corners (0.185 m ahead of each palm) pass each other: the
  // closest points of the hands touch, so both gaps vanish.
  b.palm = Eigen::Translation3d(0.36, 0, 0) * Eigen::AngleAxisd(M_PI, Vec3::UnitZ());
  const cagebench::Loop loop = cagebench::two_hand_loop(pr2(), a, b);
  EXPECT_LT(cagebench::longest_gap(loop), 1e-12);
  EXPECT_GT(loop.tools[0].size(), 3u);
  EXPECT_GT(loop.tools[1].size(), 3u);
}

class GripperJsonErrors : public ::testing::Test {
 protected:
  nlohmann::json base() {
    return cagebench::read_json_file(
        (std::filesystem::path(CAGEBENCH_SOURCE_DIR) / "robots" / "pr2_gripper.json").string());
  }
  std::string error_of(const nlohmann::json& j) {
    const auto dir = std::filesystem::temp_directory_path() / "cagebench_test_gripper";
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "gripper.json").string();
    std::ofstream(path) << j.dump();
    try {
      cagebench::load_gripper(path);
    } catch (const cagebench::InputError& e) {
      return e.what();
    }
    return "no error";
  }
};

TEST_F(GripperJsonErrors, MessagesNameTheField) {
  nlohmann::json j = base();
  j["links"][0]["boxes"][1].erase("half_extents");
  EXPECT_NE(error_of(j).find("links[0].boxes[1].half_extents: missing"), std::string::npos)
      << error_of(j);

  j = base();
  j["joints"][1]["axis"] = {0, 1};
  EXPECT_NE(error_of(j).find("joints[1].axis: expected 3 numbers"), std::string::npos);

  j = base();
  j["joints"][2]["parent"] = "thumb";
  EXPECT_NE(error_of(j).find("joints[2].parent: no link named thumb"), std::string::npos);

  j = base();
  j["joints"][3].erase("mimic");
  EXPECT_NE(error_of(j).find("joints[3].mimic: missing"), std::string::npos);

  j = base();
  j["joints"][0]["range"] = {0.5, 0.1};
  EXPECT_NE(error_of(j).find("joints[0].range: expected lower < upper"), std::string::npos);

  j = base();
  j["caging_loop"]["pad_corners"][1]["box"] = "palmrest";
  EXPECT_NE(error_of(j).find("caging_loop.pad_corners[1]: no box palmrest"), std::string::npos);

  j = base();
  j["joints"][1]["axis"] = {0, 1, 0};
  EXPECT_NE(error_of(j).find("joints.r_finger_joint: every joint must turn about"),
            std::string::npos)
      << error_of(j);

  j = base();
  j["caging_loop"]["pad_corners"][0]["corner"] = {1, -1};  // a front corner: not on the window
  EXPECT_NE(error_of(j).find("caging_loop: "), std::string::npos) << error_of(j);

  EXPECT_THROW(cagebench::load_gripper("/nonexistent/gripper.json"), cagebench::InputError);
}

// Runs the program with `args`; returns its exit code and standard output.
std::pair<int, std::string> run_cagebench(const std::string& args) {
  FILE* pipe = popen((std::string(CAGEBENCH_BINARY) + " " + args + " 2>/dev/null").c_str(), "r");
  std::string out;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

TEST(GripperCommand, ShowsTheLoopAtAGapAndRefusesBadAngles) {
  const auto [code, out] = run_cagebench("gripper --gap 0.05 --json");
  ASSERT_EQ(code, 0);
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_NEAR(j["phi"].get<double>(), cagebench::phi_for_gap(pr2(), 0.05), 1e-12);
  EXPECT_NEAR(j["gap"].get<double>(), 0.05, 1e-12);
  EXPECT_EQ(j["boxes"].size(), 13u);
  EXPECT_EQ(j["loop"]["tools"].size(), 1u);
  EXPECT_NEAR(j["loop"]["gap"].get<double>(), j["pad_gap"].get<double>(), 1e-12);
  EXPECT_EQ(run_cagebench("gripper --phi 2").first, 2);
  EXPECT_EQ(run_cagebench("gripper /nonexistent/gripper.json").first, 2);
  EXPECT_EQ(run_cagebench("gripper --phi 0.1 --gap 0.02").first, 2);
}

// The PR2 description whose fingertips turn `turns` whole turns over the finger range: at the
// 17 angles checked as it loads they stand as at phi 0 when `turns` is a multiple of 16, else
// some of them stand turned away from the window.
nlohmann::json spinning_tips(int turns) {
  nlohmann::json j =
      cagebench::read_json_file(std::string(CAGEBENCH_SOURCE_DIR) + "/robots/pr2_gripper.json");
  for (nlohmann::json& joint : j["joints"])
    if (joint["name"].get<std::string>().find("tip") != std::string::npos)
      joint["mimic"]["multiplier"] = 2 * std::numbers::pi * turns / 0.548;
  return j;
}

std::string write_json(const std::string& dir, const std::string& name, const nlohmann::json& j) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << j.dump();
  return path;
}

TEST(NoCagingLoop, ADescriptionOpenAtACheckedAngleIsRefusedWhenLoaded) {
  const std::string dir = cagebench::testing::fresh_temp_dir("gripper_open_window");
  const std::string path = write_json(dir, "four_turns.json", spinning_tips(4));
  try {
    cagebench::load_gripper(path);
    ADD_FAILURE() << "loaded";
  } catch (const cagebench::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": caging_loop: a pad corner is not on the window boundary at phi = 0.03425");
  }
}

// Half way between two checked angles the tips stand half a turn round: the pose has no caging
// loop, a typed outcome, which the gripper command and a poses file report as bad input (exit 2,
// one line naming the file and the element) instead of an internal error.
TEST(NoCagingLoop, APoseBetweenTheCheckedAnglesIsBadInputNamingTheFile) {
  const std::string dir = cagebench::testing::fresh_temp_dir("gripper_between_checks");
  const std::string path = write_json(dir, "sixteen_turns.json", spinning_tips(16));
  const GripperModel model = cagebench::load_gripper(path);
  const double between = 0.548 / 32;
  EXPECT_NO_THROW(cagebench::caging_loop(model, {Eigen::Isometry3d::Identity(), 0.548 / 16}));
  try {
    cagebench::caging_loop(model, {Eigen::Isometry3d::Identity(), between});
    ADD_FAILURE() << "a caging loop";
  } catch (const cagebench::NoCagingLoop& e) {
    EXPECT_EQ(e.phi(), between);
    EXPECT_EQ(e.problem(), "a pad corner is not on the window boundary");
  }

  const auto shown = cagebench::testing::run_cagebench(
      "gripper " + cagebench::testing::shell_quote(path) + " --phi 0.017125");
  EXPECT_EQ(shown.exit_code, 2);
  EXPECT_EQ(shown.out, "");
  EXPECT_EQ(
      shown.err,
      "cagebench: " + path +
          ": caging_loop: a pad corner is not on the window boundary at phi = 0.017125 (--phi)\n");

  const std::string poses =
      write_json(dir, "poses.json",
                 {{"grippers", {{{"palm", {{"position", {0, 0, 0.15}}}}, {"phi", between}}}}});
  const auto escaped = cagebench::testing::run_cagebench(
      "escape " +
      cagebench::testing::shell_quote(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/dumbbell.json") +
      " --gripper " + cagebench::testing::shell_quote(path) + " --grippers " +
      cagebench::testing::shell_quote(poses) + " --json");
  EXPECT_EQ(escaped.exit_code, 2);
  EXPECT_EQ(escaped.out, "");
  EXPECT_EQ(escaped.err, "cagebench: " + poses +
                             ": grippers[0].phi: gripper pr2_gripper has no caging loop at phi "
                             "= 0.017125: a pad corner is not on the window boundary\n");
}

}  // namespace
