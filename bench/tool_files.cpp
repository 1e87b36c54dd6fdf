#include "cagebench/bench/tool_files.hpp"

#include "cagebench/base/json_file.hpp"
#include "cagebench/base/json_read.hpp"
#include "cagebench/bench/escape_scene.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/geometry/json_points.hpp"
#include "cagebench/robots/no_caging_loop.hpp"

namespace cagebench {

std::vector<OrientedBox> boxes_from_json(const nlohmann::json& document, const std::string& file) {
  const JsonField root(document, file);
  const JsonField list = root.has("boxes") ? root.member("boxes") : root;
  if (!list.is_array()) list.fail("expected a list of boxes or {\"boxes\": [...]}");
  std::vector<OrientedBox> boxes;
  for (const JsonField& b : list.elements()) {
    OrientedBox box;
    box.center = read_vec3(b.member("center"));
    const JsonField half_extents = b.member("half_extents");
    box.half_extents = read_vec3(half_extents);
    if (box.half_extents.minCoeff() <= 0) half_extents.fail("expected positive numbers");
    if (const auto rotation = b.optional_member("rotation"))
      box.rotation = read_rotation_rows(*rotation);
    boxes.push_back(box);
  }
  return boxes;
}

std::vector<GripperPose> poses_from_json(const nlohmann::json& document, const GripperModel& model,
                                         const std::string& file) {
  const JsonField root(document, file);
  const JsonField list = root.has("grippers") ? root.member("grippers")
                         : root.has("poses")  ? root.member("poses")
                                              : root;
  if (!list.is_array() || list.require_array() == 0)
    list.fail(
        "expected a list of gripper poses, {\"grippers\": [...]} or synth's {\"poses\": "
        "[...]}");
  std::vector<GripperPose> poses;
  for (const JsonField& g : list.elements()) {
    GripperPose pose;
    // Within the gripper's finger range ("expected a number in [0, 0.548], got 2.0").
    const JsonField phi = g.member("phi");
    pose.phi = phi.number_in(closed_range(model.phi_min, model.phi_max));
    // A finger angle between those checked as the description was loaded may still leave the
    // window open: no caging loop, so no cage to test.
    try {
      caging_loop(model, pose);
    } catch (const NoCagingLoop& e) {
      phi.fail(e.what());
    }
    // synth --json writes the palm's position and rotation beside phi, without "palm".
    const JsonField palm = g.has("palm") ? g.member("palm") : g;
    pose.palm.translation() = read_vec3(palm.member("position"));
    if (const auto rotation = palm.optional_member("rotation"))
      pose.palm.linear() = read_rotation_rows(*rotation);
    poses.push_back(pose);
  }
  return poses;
}

std::vector<KeptFeature> kept_features_from_files(const std::string& neck_file,
                                                  const std::string& fork_file) {
  std::vector<KeptFeature> features;
  if (!neck_file.empty())
    features = kept_features(neck_from_json(read_json_file(neck_file), neck_file));
  if (!fork_file.empty()) {
    const std::vector<KeptFeature> fork =
        kept_features(fork_from_json(read_json_file(fork_file), fork_file));
    features.insert(features.end(), fork.begin(), fork.end());
  }
  return features;
}

}  // namespace cagebench
