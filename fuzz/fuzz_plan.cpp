// Fuzz target for plan reports (`render --escape-path`): the escape path of the first escaped run
// and of run 1, and which report it came from.

#include "fuzz_input.hpp"

#include "cagebench/base/json_file.hpp"
#include "cagebench/bench/plan_json.hpp"

#include <nlohmann/json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cagebench;
  const std::string path = fuzz::write_input(data, size, "plan.json");
  for (const int run : {-1, 1})
    fuzz::refusal_is_fine([&] {
      const nlohmann::json plan = read_json_file(path);
      escape_path_from_json(plan, path, run);
      escape_report_key(plan, path);
    });
  return 0;
}
