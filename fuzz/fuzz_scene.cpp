// Fuzz target for scene files: load_scene, as every command taking a SCENE reads it.

#include "fuzz_input.hpp"

#include "cagebench/bench/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = cagebench::fuzz::write_input(data, size, "scene.json");
  cagebench::fuzz::refusal_is_fine([&] { cagebench::load_scene(path); });
  return 0;
}
