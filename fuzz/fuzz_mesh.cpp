// Fuzz target for the mesh readers, one program per format: the input is a file with extension
// CAGEBENCH_FUZZ_EXTENSION, read as `cagebench info` and every object argument read it (a .ply
// holding only vertices goes to the point-cloud reader, as the intake sends it).

#include "fuzz_input.hpp"

#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cagebench;
  const std::string path = fuzz::write_input(data, size, "input." CAGEBENCH_FUZZ_EXTENSION);
  fuzz::refusal_is_fine([&] {
    if (is_point_cloud_file(path)) {
      read_point_cloud(path);
    } else {
      MeshReadInfo info;
      read_mesh(path, &info);
    }
  });
  return 0;
}
