// Fuzz target for gripper descriptions: load_gripper and what `cagebench gripper` computes from
// it at both ends of the finger range (boxes, gaps, caging loop, window point).

#include "fuzz_input.hpp"

#include "cagebench/robots/gripper.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cagebench;
  const std::string path = fuzz::write_input(data, size, "gripper.json");
  fuzz::refusal_is_fine([&] {
    const GripperModel model = load_gripper(path);
    for (const double phi : {model.phi_min, model.phi_max}) {
      const GripperPose pose{Eigen::Isometry3d::Identity(), phi};
      caging_loop(model, pose);
      link_boxes(model, pose);
      gap(model, phi);
      pad_gap(model, phi);
      window_point(model, pose);
    }
    phi_for_gap(model, gap(model, model.phi_max) / 2);
  });
  return 0;
}
