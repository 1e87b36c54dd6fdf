// Fuzz target for the point-cloud readers, one program per format: the input is a file with
// extension CAGEBENCH_FUZZ_EXTENSION given to read_point_cloud.

#include "fuzz_input.hpp"

#include "cagebench/mesh/point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cagebench;
  const std::string path = fuzz::write_input(data, size, "input." CAGEBENCH_FUZZ_EXTENSION);
  fuzz::refusal_is_fine([&] { read_point_cloud(path); });
  return 0;
}
