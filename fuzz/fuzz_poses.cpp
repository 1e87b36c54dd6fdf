// Fuzz target for gripper pose files (`escape --grippers`, `plan --grippers`), read for the PR2
// gripper, and the boxes placed at those poses.

#include "fuzz_input.hpp"

#include "cagebench/base/json_file.hpp"
#include "cagebench/bench/escape_scene.hpp"
#include "cagebench/bench/tool_files.hpp"
#include "cagebench/robots/gripper.hpp"

#include <nlohmann/json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cagebench;
  static const GripperModel model = load_gripper(default_gripper_path());
  const std::string path = fuzz::write_input(data, size, "poses.json");
  fuzz::refusal_is_fine([&] {
    const std::vector<GripperPose> poses = poses_from_json(read_json_file(path), model, path);
    gripper_obstacles(model, poses);
  });
  return 0;
}
