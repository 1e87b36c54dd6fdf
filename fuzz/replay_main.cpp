// A main for a fuzz target outside libFuzzer: runs LLVMFuzzerTestOneInput once on every file
// named on the command line or found (recursively) in a folder named there, so that a normal
// build replays the seed corpus and the kept regression inputs as a test. A finding ends the
// program as it would under the fuzzer (uncaught exception, crash); otherwise it prints how many
// inputs ran and exits 0. With $CAGEBENCH_FUZZ_VERBOSE set, each file's name goes to stderr first.
// Exits 2 for a path that does not exist or a folder holding no input.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

// The regular files `path` names: itself, or those below it, sorted.
std::vector<fs::path> inputs_of(const fs::path& path) {
  std::vector<fs::path> files;
  if (fs::is_directory(path)) {
    for (const auto& entry : fs::recursive_directory_iterator(path))
      if (entry.is_regular_file()) files.push_back(entry.path());
  } else if (fs::is_regular_file(path)) {
    files.push_back(path);
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

int main(int argc, char** argv) {
  const bool verbose = std::getenv("CAGEBENCH_FUZZ_VERBOSE") != nullptr;
  std::size_t replayed = 0;
  for (int a = 1; a < argc; ++a) {
    const std::vector<fs::path> files = inputs_of(argv[a]);
    if (files.empty()) {
      std::cerr << argv[a] << ": no input files there\n";
      return 2;
    }
    for (const fs::path& file : files) {
      if (verbose) std::cerr << file.string() << '\n';
      std::ifstream in(file, std::ios::binary);
      const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                    std::istreambuf_iterator<char>());
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++replayed;
    }
  }
  std::cout << "replayed " << replayed << " inputs\n";
  return 0;
}
