// Fuzz target for suite files: load_suite, as `cagebench suite` reads it. The suite lies in a
// scratch folder beside copies of the repository's scene files, so that the scene files it names
// (and its object globs) resolve as they do next to scenes/*.suite.json.

#include "fuzz_input.hpp"

#include "cagebench/bench/scene.hpp"

#include <filesystem>

namespace {

// Copies scenes/*.json of the source tree into scratch_dir()/suite once.
void copy_scene_files() {
  namespace fs = std::filesystem;
  const fs::path folder = fs::path(cagebench::fuzz::scratch_dir()) / "suite";
  fs::create_directories(folder);
  for (const auto& entry : fs::directory_iterator(fs::path(CAGEBENCH_SOURCE_DIR) / "scenes"))
    if (entry.path().extension() == ".json")
      fs::copy_file(entry.path(), folder / entry.path().filename(),
                    fs::copy_options::overwrite_existing);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool copied = (copy_scene_files(), true);
  (void)copied;
  const std::string path = cagebench::fuzz::write_input(data, size, "suite/input.suite.json");
  cagebench::fuzz::refusal_is_fine([&] { cagebench::load_suite(path); });
  return 0;
}
