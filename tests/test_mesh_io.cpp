// Mesh intake: formats round-trip, and every kind of bad input gives an InputError.

#include "cagebench/base/error.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace {

using cagebench::SurfaceMesh;

SurfaceMesh unit_cube() {
  SurfaceMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

std::string temp_path(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / "cagebench_test_mesh_io";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(MeshIo, CubeIsASolidWithUnitVolumeInEveryWrittenFormat) {
  for (const std::string ext : {"off", "obj", "stl"}) {
    const std::string path = temp_path("cube." + ext);
    cagebench::write_mesh(path, unit_cube());
    const SurfaceMesh m = cagebench::read_mesh(path);
    const cagebench::MeshReport r = cagebench::analyze_mesh(m);
    EXPECT_EQ(r.vertices, 8u) << ext;
    EXPECT_EQ(r.faces, 12u) << ext;
    EXPECT_TRUE(cagebench::is_solid_surface(r)) << ext;
    EXPECT_NEAR(r.volume, 1.0, 1e-6) << ext;
  }
}

TEST(MeshIo, MissingFileAndUnknownFormatAreInputErrors) {
  EXPECT_THROW(cagebench::read_mesh(temp_path("does-not-exist.off")), cagebench::InputError);
  const std::string odd = temp_path("cube.xyz");
  std::ofstream(odd) << "1 2 3\n";
  EXPECT_THROW(cagebench::read_mesh(odd), cagebench::InputError);
}

}  // namespace
