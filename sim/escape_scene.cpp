#include "sim/escape_scene.hpp"

namespace cage {

std::vector<ObstacleBox> gripper_obstacles(const GripperModel& model,
                                           const std::vector<GripperPose>& poses) {
  std::vector<ObstacleBox> boxes;
  for (const GripperPose& pose : poses)
    for (const LinkBox& b : link_boxes(model, pose))
      boxes.push_back({b.center, b.rotation, b.half_extents});
  return boxes;
}

std::vector<GripperPose> opened(const GripperModel& model, std::vector<GripperPose> poses) {
  for (GripperPose& p : poses) p.phi = model.phi_max;
  return poses;
}

std::vector<KeptFeature> kept_features(const CagingFeature& feature) {
  if (feature.kind == "neck")
    return {KeptFeature{feature.neck.path, feature.neck.epsilon, feature.neck.d}};
  return {KeptFeature{feature.fork.p, feature.fork.epsilon, 0},
          KeptFeature{feature.fork.p_prime, feature.fork.epsilon, 0}};
}

EscapeSetup synthesis_escape_setup(const SurfaceMesh& object, const TetData& tets,
                                   const GripperModel& model, const SceneSynthesis& synthesis,
                                   bool open_grippers) {
  EscapeSetup setup;
  setup.object = object;
  setup.tets = tets;
  const CertifiedSynthesis& s = synthesis.synthesis;
  std::vector<GripperPose> poses = s.result.poses;
  const CagingFeature* feature = synthesis.feature();
  if (!s.result.caged) {
    // The last attempt that reached the verifier: a complete configuration that did not certify.
    poses.clear();
    for (std::size_t i = s.result.attempts.size(); i-- > 0;)
      if (s.certificate_of.size() > i && s.certificate_of[i] >= 0) {
        poses = s.result.attempts[i].poses;
        const std::size_t site = s.result.attempts[i].site;
        if (site < s.site_feature.size()) feature = &synthesis.features[s.site_feature[site]];
        break;
      }
  }
  if (poses.empty()) return setup;
  setup.obstacles = gripper_obstacles(model, open_grippers ? opened(model, poses) : poses);
  // The loop is that of the configuration as synthesised: an opened gripper is measured against
  // the loop it was meant to hold.
  setup.loop =
      poses.size() == 1 ? caging_loop(model, poses[0]) : two_hand_loop(model, poses[0], poses[1]);
  if (feature) setup.features = kept_features(*feature);
  return setup;
}

}  // namespace cage
