// Fuzz target for a suite's results.json as `cagebench table --compare OLD NEW` reads it: the
// input is both folders' results.json (the comparison walks every key of both).

#include "fuzz_input.hpp"

#include "cagebench/bench/suite.hpp"

#include <filesystem>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cagebench;
  const std::string path = fuzz::write_input(data, size, "results/results.json");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  fuzz::refusal_is_fine([&] { cli::compare_results(dir, dir); });
  return 0;
}
