// Fuzz target for box files (`escape --boxes`, `escape --open-boxes`, `plan --boxes`).

#include "fuzz_input.hpp"

#include "cagebench/base/json_file.hpp"
#include "cagebench/bench/tool_files.hpp"

#include <nlohmann/json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cagebench;
  const std::string path = fuzz::write_input(data, size, "boxes.json");
  fuzz::refusal_is_fine([&] { boxes_from_json(read_json_file(path), path); });
  return 0;
}
