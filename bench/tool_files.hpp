#pragma once
// The caging-tool files that `escape`, `plan` and `render` take: boxes and gripper poses
// (formats in docs/cli.md).

#include "cagebench/certificate/kept_feature.hpp"
#include "cagebench/geometry/oriented_box.hpp"
#include "cagebench/robots/gripper.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace cagebench {

// Boxes: a list, or an object with "boxes": [...]; each {"center": [x,y,z], "half_extents":
// [hx,hy,hz], "rotation": [[row], [row], [row]] (optional, identity)} in metres, world space.
// This is the "boxes" list `cagebench gripper --json` prints. Throws InputError naming `file` and
// the field for a malformed document.
std::vector<OrientedBox> boxes_from_json(const nlohmann::json& document, const std::string& file);

// Gripper poses: a list, {"grippers": [...]} or synth's {"poses": [...]}; each {"palm":
// {"position": [x,y,z], "rotation": [[row], [row], [row]]}, "phi": finger angle} (rotation
// optional, identity; "palm" may be left out, its members beside "phi", as synth writes them), phi
// within the model's finger range and with a caging loop there. Throws InputError naming `file`
// and the field otherwise.
std::vector<GripperPose> poses_from_json(const nlohmann::json& document, const GripperModel& model,
                                         const std::string& file);

// What a deformable object keeps for the neck in `neck_file` and the double fork in `fork_file`
// (either may be empty: none), as kept_features (bench/escape_scene.hpp) gives them. Throws
// InputError for a file that cannot be read or is not a neck or fork report.
std::vector<KeptFeature> kept_features_from_files(const std::string& neck_file,
                                                  const std::string& fork_file);

}  // namespace cagebench
