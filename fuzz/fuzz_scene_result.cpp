// Fuzz target for a suite's scene result files (DIR/scenes/NAME.json, read by `cagebench table`
// DIR): read as write_suite_tables reads each one, then made into the tables (CSV and Markdown).

#include "fuzz_input.hpp"

#include "cagebench/base/json_file.hpp"
#include "cagebench/base/json_read.hpp"
#include "cagebench/bench/stage_results.hpp"
#include "cagebench/bench/suite.hpp"
#include "cagebench/bench/table.hpp"

#include <nlohmann/json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cagebench;
  const std::string path = fuzz::write_input(data, size, "scenes/scene.json");
  fuzz::refusal_is_fine([&] {
    const nlohmann::json document = read_json_file(path);
    const JsonField field(document, path);
    if (!field.member("complete").boolean()) return;
    const std::vector<cli::SceneResult> scenes = {cli::scene_result_from_json(field)};
    for (const cli::Table& table : cli::suite_tables(scenes)) {
      cli::to_csv(table);
      cli::to_markdown(table);
    }
  });
  return 0;
}
