// Fuzz target for double-fork files (`verify --fork`, `escape --fork`, `render --fork`): the
// first and second entry read, and the features a deformable object keeps for it.

#include "fuzz_input.hpp"

#include "cagebench/base/json_file.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/tool_files.hpp"

#include <nlohmann/json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cagebench;
  const std::string path = fuzz::write_input(data, size, "fork.json");
  fuzz::refusal_is_fine([&] { kept_features_from_files("", path); });
  fuzz::refusal_is_fine([&] { fork_from_json(read_json_file(path), path, 1); });
  return 0;
}
