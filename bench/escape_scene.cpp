#include "cagebench/bench/escape_scene.hpp"

namespace cagebench {

std::vector<OrientedBox> gripper_obstacles(const GripperModel& model,
                                           const std::vector<GripperPose>& poses) {
  std::vector<OrientedBox> boxes;
  for (const GripperPose& pose : poses)
    for (const LinkBox& b : link_boxes(model, pose)) boxes.push_back(b.box);
  return boxes;
}

std::vector<GripperPose> opened(const GripperModel& model, std::vector<GripperPose> poses) {
  for (GripperPose& p : poses) p.phi = model.phi_max;
  return poses;
}

std::vector<GripperPose> released(const GripperModel& model, std::vector<GripperPose> poses) {
  if (poses.size() > 1) poses.resize(1);
  return opened(model, std::move(poses));
}

std::vector<KeptFeature> kept_features(const CagingFeature& feature) {
  // A handle: the material about h (within its clearance) moves rigidly, so h stays a closed
  // curve in the object (the deformations the linking certificate covers).
  if (const auto* handle = std::get_if<HandleFeature>(&feature)) {
    Polyline ring = handle->interior.points;
    if (!ring.empty()) ring.push_back(ring.front());
    return {KeptFeature{ring, handle->interior.clearance, 0}};
  }
  if (const Neck* neck = std::get_if<Neck>(&feature))
    return {KeptFeature{neck->path, neck->epsilon, neck->d}};
  const DoubleFork& fork = std::get<DoubleFork>(feature);
  return {KeptFeature{fork.p, fork.epsilon, 0}, KeptFeature{fork.p_prime, fork.epsilon, 0}};
}

std::string configuration_name(const EscapeConfiguration& configuration) {
  if (configuration.certified) return "certified cage";
  return configuration.poses.empty() ? "none" : "uncertified";
}

std::string nothing_to_test_reason(const SceneSynthesis& synthesis) {
  return synthesis.features.empty() ? "no neck and no double fork found"
                                    : "no attempt reached the verifier";
}

EscapeConfiguration escape_configuration(const SceneSynthesis& synthesis) {
  EscapeConfiguration c;
  const CertifiedSynthesis& s = synthesis.synthesis;
  if (s.result.caged) {
    c.certified = true;
    c.poses = s.result.poses;
    c.feature = synthesis.feature();
    c.certificate = &s.certificate;
    return c;
  }
  for (std::size_t i = s.result.attempts.size(); i-- > 0;) {
    if (i >= s.certificate_of.size() || s.certificate_of[i] < 0) continue;
    c.attempt = int(i);
    c.poses = s.result.attempts[i].poses;
    c.certificate = &s.certificates[s.certificate_of[i]];
    const std::size_t site = s.result.attempts[i].site;
    c.feature = site < s.site_feature.size() ? &synthesis.features[s.site_feature[site]]
                                             : synthesis.feature();
    break;
  }
  return c;
}

EscapeSetup synthesis_escape_setup(const SurfaceMesh& object, const TetMesh& tets,
                                   const GripperModel& model, const SceneSynthesis& synthesis,
                                   bool open_grippers) {
  EscapeSetup setup;
  setup.object = object;
  setup.tets = tets;
  const EscapeConfiguration c = escape_configuration(synthesis);
  if (c.poses.empty()) return setup;
  setup.obstacles = gripper_obstacles(model, open_grippers ? released(model, c.poses) : c.poses);
  setup.loop = c.poses.size() == 1 ? caging_loop(model, c.poses[0])
                                   : two_hand_loop(model, c.poses[0], c.poses[1]);
  if (c.feature) setup.features = kept_features(*c.feature);
  return setup;
}

}  // namespace cagebench
