// Fuzz target for loop files (`verify --loop`, `escape --loop`, `plan --loop`, `render --loop`):
// the first and second entry read, and the loop's gap and kind as `render` reports them.

#include "fuzz_input.hpp"

#include "cagebench/base/json_file.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/certificate/loop.hpp"

#include <nlohmann/json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cagebench;
  const std::string path = fuzz::write_input(data, size, "loop.json");
  for (std::size_t index = 0; index < 2; ++index)
    fuzz::refusal_is_fine([&] {
      const Loop loop = loop_from_json(read_json_file(path), path, index);
      longest_gap(loop);
      is_augmented(loop);
    });
  return 0;
}
