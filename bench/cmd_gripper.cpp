// `cagebench gripper [DESCRIPTION]`: checks a gripper description (JSON, or URDF with its
// annotation) and shows its kinematics and caging loop at one closing value phi (or gap), in the
// palm frame.

#include "cagebench/base/error.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/robots/no_caging_loop.hpp"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <iostream>
#include <numbers>
#include <optional>
#include <sstream>

namespace cagebench::cli::gripper_command {
namespace {

std::string point_text(const Vec3& p) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(5) << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

const CommandRegistration registration{Command{
    "gripper",
    "Check a gripper description and show its boxes, gap and caging loop at a finger angle.", 20,
    [](CLI::App& app) {
      struct Options {
        std::string file;
        std::optional<double> phi;
        std::optional<double> gap;
        bool json = false;
      };
      auto o = std::make_shared<Options>();
      app.add_option("DESCRIPTION", o->file,
                     "Gripper description (JSON) or URDF annotation (robots/README.md); default: "
                     "the PR2 gripper");
      auto* phi = app.add_option("--phi", o->phi,
                                 "Closing value phi (a finger angle in radians, or a finger "
                                 "travel in metres for sliding fingers), within the gripper's "
                                 "finger range (default: fully open)")
                      ->check(number_in(closed_range(-std::numbers::pi, std::numbers::pi)));
      app.add_option("--gap", o->gap,
                     "Fingertip gap in metres instead of an angle, within the gripper's gap "
                     "range")
          ->check(number_in(kLengthOrZero))
          ->excludes(phi);
      app.add_flag("--json", o->json, "Print JSON (keys documented in docs/cli.md)");
      return [o]() {
        const std::string path = o->file.empty() ? default_gripper_path() : o->file;
        const GripperModel model = load_gripper(path);
        double angle = model.phi_max;
        if (o->phi) {
          const NumberRange finger_range = closed_range(model.phi_min, model.phi_max);
          if (!finger_range.contains(*o->phi))
            throw InputError("--phi: " + finger_range.refusal(number_text(*o->phi)) +
                             " (the finger range of " + model.name + ")");
          angle = *o->phi;
        }
        if (o->gap) {
          const NumberRange gap_range =
              closed_range(gap(model, model.phi_min), gap(model, model.phi_max));
          if (!gap_range.contains(*o->gap))
            throw InputError("--gap: " + gap_range.refusal(number_text(*o->gap)) +
                             " (the gap range of " + model.name + ")");
          angle = phi_for_gap(model, *o->gap);
        }
        const GripperPose pose{Eigen::Isometry3d::Identity(), angle};
        // Angles between those checked as the description was loaded may leave the window open.
        Loop loop;
        try {
          loop = caging_loop(model, pose);
        } catch (const NoCagingLoop& e) {
          throw InputError(path + ": caging_loop: " + e.problem() + " at phi = " +
                           number_text(e.phi()) + " (" + (o->gap ? "--gap" : "--phi") + ")");
        }
        const auto boxes = link_boxes(model, pose);
        if (o->json) {
          nlohmann::json jb = nlohmann::json::array();
          for (const LinkBox& b : boxes) {
            nlohmann::json rot = nlohmann::json::array();
            for (int r = 0; r < 3; ++r)
              rot.push_back({b.box.rotation(r, 0), b.box.rotation(r, 1), b.box.rotation(r, 2)});
            jb.push_back({{"link", b.link},
                          {"part", b.part},
                          {"center", to_json(b.box.center)},
                          {"rotation", rot},
                          {"half_extents", to_json(b.box.half_extents)}});
          }
          nlohmann::json joint_types = nlohmann::json::object();
          for (const GripperJoint& joint : model.joints)
            joint_types[joint.name] = joint.type == JointType::kRevolute    ? "revolute"
                                      : joint.type == JointType::kPrismatic ? "prismatic"
                                                                            : "fixed";
          const nlohmann::json j = {
              {"file", path},
              {"gripper", model.name},
              {"phi", angle},
              {"phi_range", {model.phi_min, model.phi_max}},
              {"gap", gap(model, angle)},
              {"gap_range", {gap(model, model.phi_min), gap(model, model.phi_max)}},
              {"usable_max_gap", model.gap.usable_max},
              {"gap_model",
               model.gap.model == GapModel::kTransmission ? "transmission" : "pad_distance"},
              {"closing_joint", model.finger_angle_joint},
              {"joint_types", joint_types},
              {"pad_gap", pad_gap(model, angle)},
              {"tool_point", to_json(Vec3(model.tool_frame.translation()))},
              {"window_point", to_json(window_point(model, pose))},
              {"boxes", jb},
              {"loop", to_json(loop)}};
          std::cout << j.dump(2) << '\n';
          return kExitOk;
        }
        std::cout << model.name << " (" << path << ")\n"
                  << "  closing joint " << model.finger_angle_joint << " at phi " << angle
                  << " (range " << model.phi_min << " .. " << model.phi_max << ")\n";
        if (model.gap.model == GapModel::kTransmission)
          std::cout << "  gap " << gap(model, angle) << " m (transmission), "
                    << pad_gap(model, angle) << " m between the pad corners; usable up to "
                    << model.gap.usable_max << " m\n";
        else
          std::cout << "  gap " << gap(model, angle) << " m between the pad corners; up to "
                    << model.gap.usable_max << " m\n";
        std::cout << "  " << boxes.size() << " boxes in " << model.links.size() << " links, "
                  << model.joints.size() << " joints\n"
                  << "  caging loop in the palm frame (" << loop.tools.front().size()
                  << " points, pad -> palm -> pad, then the gap):\n";
        for (const Vec3& p : loop.tools.front()) std::cout << "    " << point_text(p) << '\n';
        return kExitOk;
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::gripper_command
