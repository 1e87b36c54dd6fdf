// Mesh intake: formats round-trip, and every kind of bad input gives an InputError.

#include "cagebench/base/error.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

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

std::string write_bytes(const std::string& name, const std::string& bytes) {
  const std::string path = temp_path(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string little_endian(std::uint32_t value) {
  std::string bytes;
  for (int k = 0; k < 4; ++k) bytes += static_cast<char>((value >> (8 * k)) & 0xff);
  return bytes;
}

std::string floats(std::initializer_list<float> values) {
  std::string bytes;
  for (float v : values) bytes.append(reinterpret_cast<const char*>(&v), sizeof(v));
  return bytes;
}

// read_mesh refuses the file with one printable line naming `count`. These files declare
// gigabytes in a few bytes; the checks run before anything is allocated for the declared
// counts, so the memory used stays bounded by the file's size (no timing or memory assertion).
void expect_refused_naming(const std::string& path, const std::string& count) {
  try {
    cagebench::read_mesh(path);
    ADD_FAILURE() << path << ": read without error";
  } catch (const cagebench::InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(count), std::string::npos) << message;
    EXPECT_NE(message.find(path), std::string::npos) << message;
    for (unsigned char c : message) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << message;
  }
}

const std::string kPlyVertexHeader =
    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";

TEST(MeshIo, PlyDeclaringHugeFaceCountIsRefused) {
  expect_refused_naming(
      write_bytes("huge_faces.ply", "ply\nformat ascii 1.0\n" + kPlyVertexHeader +
                                        "element face 4000000000\n"
                                        "property list uchar int vertex_indices\nend_header\n"
                                        "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
      "4000000000");
}

TEST(MeshIo, PlyFaceDeclaringHugeListCountIsRefused) {
  const std::string header = "element face 1\nproperty list uint int vertex_indices\nend_header\n";
  expect_refused_naming(
      write_bytes("huge_list_ascii.ply", "ply\nformat ascii 1.0\n" + kPlyVertexHeader + header +
                                             "0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n"),
      "1000000000");
  expect_refused_naming(
      write_bytes("huge_list_binary.ply",
                  "ply\nformat binary_little_endian 1.0\n" + kPlyVertexHeader + header +
                      floats({0, 0, 0, 1, 0, 0, 0, 1, 0}) + little_endian(1000000000) +
                      little_endian(0) + little_endian(1) + little_endian(2)),
      "1000000000");
}

// A triangle in COLLADA with `index_list` as its <p> and `count` as its array's declared count.
std::string collada_triangle(const std::string& index_list, const std::string& count = "9") {
  return "<?xml version=\"1.0\"?>\n<COLLADA version=\"1.4.1\"><library_geometries>"
         "<geometry id=\"m\"><mesh><source id=\"s\"><float_array id=\"a\" count=\"" +
         count +
         "\">0 0 0 1 0 0 0 1 0</float_array><technique_common><accessor source=\"#a\" "
         "count=\"3\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" "
         "type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor></technique_common>"
         "</source><vertices id=\"v\"><input semantic=\"POSITION\" source=\"#s\"/></vertices>"
         "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>" +
         index_list +
         "</p></triangles></mesh></geometry></library_geometries><library_visual_scenes>"
         "<visual_scene id=\"vs\"><node id=\"n\"><instance_geometry url=\"#m\"/></node>"
         "</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#vs\"/>"
         "</scene></COLLADA>\n";
}

// assimp's COLLADA parser reads "1]2" in an index list as an endless list (gigabytes within
// seconds, found by fuzzing): the reader refuses it first, and a declared array count beyond the
// file's size.
TEST(MeshIo, ColladaWithNonNumericIndexListOrHugeArrayCountIsRefused) {
  const SurfaceMesh triangle =
      cagebench::read_mesh(write_bytes("triangle.dae", collada_triangle("0 1 2")));
  EXPECT_EQ(triangle.faces.size(), 1u);
  expect_refused_naming(write_bytes("stray.dae", collada_triangle("0 1]2")), "<p> holds");
  expect_refused_naming(write_bytes("huge_count.dae", collada_triangle("0 1 2", "4000000000")),
                        "4000000000 values");
}

// Found by fuzzing: a header line the check did not know ("prope\0\0rty float z") made it count
// the body's tokens otherwise than assimp, which then took a list count of 34294967295 (wrapped
// to 32 bits) and asked for 34 GB. Unknown header lines are refused, and an ASCII list count is
// checked against its own line, as assimp reads one element per line.
TEST(MeshIo, PlyUnknownHeaderLineAndListLongerThanItsLineAreRefused) {
  const std::string faces = "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n";
  const std::string nul_line("prope\0rty float z\n", 18);
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n";
  expect_refused_naming(write_bytes("unknown_line.ply", header + nul_line + faces + body),
                        "unknown PLY header line 'prope\\x00rty float z'");
  const std::string long_list = "0 0 0\n1 0 0\n0 1 0\n7 0 1 2\n3 0 2 1 0 1 2 0 1 2\n";
  expect_refused_naming(write_bytes("long_list.ply", "ply\nformat ascii 1.0\n" + kPlyVertexHeader +
                                                         faces + long_list),
                        "its line holds 3 more");
}

TEST(MeshIo, OffFaceWithHugeCornerCountIsRefused) {
  expect_refused_naming(
      write_bytes("huge_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n"),
      "1000000000 corners");
}

TEST(MeshIo, OffDeclaringHugeVertexCountIsRefused) {
  expect_refused_naming(
      write_bytes("huge_vertices.off", "OFF\n1000000000000 1 0\n0 0 0\n3 0 0 0\n"),
      "1000000000000 vertices");
}

TEST(MeshIo, OffBeyondTheMemoryLimitIsRefused) {
  const std::string path = temp_path("limit.off");
  cagebench::write_mesh(path, unit_cube());
  setenv("CAGEBENCH_MAX_MEMORY", "100", 1);
  expect_refused_naming(path, "CAGEBENCH_MAX_MEMORY=100");
  setenv("CAGEBENCH_MAX_MEMORY", "lots", 1);
  EXPECT_THROW(cagebench::read_mesh(path), cagebench::InputError);
  unsetenv("CAGEBENCH_MAX_MEMORY");
  EXPECT_EQ(cagebench::read_mesh(path).faces.size(), 12u);
}

// A GLB of one triangle: a JSON chunk and a binary chunk of 3 float positions and 3 indices.
std::string triangle_glb(std::uint32_t declared_total, std::uint32_t declared_bin_length) {
  std::string json =
      R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
      R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
      R"("buffers":[{"byteLength":44}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},)"
      R"({"buffer":0,"byteOffset":36,"byteLength":6}],"accessors":[{"bufferView":0,)"
      R"("componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},)"
      R"({"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]})";
  while (json.size() % 4 != 0) json += ' ';
  std::string bin = floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
  bin += std::string("\0\0\1\0\2\0\0\0", 8);
  std::string chunks = little_endian(static_cast<std::uint32_t>(json.size())) + "JSON" + json +
                       little_endian(declared_bin_length) + std::string("BIN\0", 4) + bin;
  const std::uint32_t total = static_cast<std::uint32_t>(12 + chunks.size());
  return "glTF" + little_endian(2) + little_endian(declared_total ? declared_total : total) +
         chunks;
}

TEST(MeshIo, GlbDeclaringHugeLengthIsRefused) {
  expect_refused_naming(write_bytes("huge_total.glb", triangle_glb(4000000000u, 44)), "4000000000");
  expect_refused_naming(write_bytes("huge_chunk.glb", triangle_glb(0, 4000000000u)), "4000000000");
}

TEST(MeshIo, SmallValidOffPlyAndGlbStillRead) {
  const std::string off = temp_path("valid.off");
  cagebench::write_mesh(off, unit_cube());
  EXPECT_EQ(cagebench::read_mesh(off).faces.size(), 12u);
  const std::string header = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_EQ(cagebench::read_mesh(
                write_bytes("valid_ascii.ply", "ply\nformat ascii 1.0\n" + kPlyVertexHeader +
                                                   header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"))
                .faces.size(),
            1u);
  EXPECT_EQ(cagebench::read_mesh(
                write_bytes("valid_binary.ply",
                            "ply\nformat binary_little_endian 1.0\n" + kPlyVertexHeader + header +
                                floats({0, 0, 0, 1, 0, 0, 0, 1, 0}) + std::string("\3", 1) +
                                little_endian(0) + little_endian(1) + little_endian(2)))
                .faces.size(),
            1u);
  EXPECT_EQ(cagebench::read_mesh(write_bytes("valid.glb", triangle_glb(0, 44))).faces.size(), 1u);
}

// A tetrahedron (outward) with its corners scaled by `scale` and its faces flipped when asked.
std::string tetrahedron_off(double scale, bool inward) {
  std::string off = "OFF\n4 4 0\n0 0 0\n" + std::to_string(scale) + " 0 0\n0 " +
                    std::to_string(scale) + " 0\n0 0 " + std::to_string(scale) + "\n";
  off += inward ? "3 0 1 2\n3 0 3 1\n3 1 3 2\n3 0 2 3\n" : "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  return off;
}

TEST(MeshIo, CoordinatesBeyondTheComputableRangeAreRefusedWithTheReason) {
  const std::string path = write_bytes(
      "huge_coordinates.off",
      "OFF\n4 4 0\n0 0 0\n1e300 0 0\n0 1e300 0\n0 0 1e300\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  try {
    (void)cagebench::read_mesh(path);
    FAIL() << "a coordinate of 1e300 was accepted";
  } catch (const cagebench::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("vertex 1 has a coordinate of magnitude 1e300"), std::string::npos) << what;
    EXPECT_NE(what.find("rescale"), std::string::npos) << what;
  }
  // Up to the bound a mesh still reads, and an ordinary size is solid.
  EXPECT_EQ(
      cagebench::read_mesh(write_bytes("large.off", tetrahedron_off(1e99, false))).vertices.size(),
      4u);
}

TEST(MeshIo, ASolidsProblemsSayInwardOnlyForANegativeVolume) {
  using cagebench::analyze_mesh;
  using cagebench::read_mesh;
  using cagebench::solid_surface_problems;
  EXPECT_TRUE(solid_surface_problems(
                  analyze_mesh(read_mesh(write_bytes("tet.off", tetrahedron_off(1, false)))))
                  .empty());
  EXPECT_EQ(solid_surface_problems(
                analyze_mesh(read_mesh(write_bytes("inward.off", tetrahedron_off(1, true))))),
            std::vector<std::string>{"oriented inward"});
  // Corners 1e-300 apart: every area and the volume underflow to zero; that is no orientation.
  SurfaceMesh tiny = read_mesh(write_bytes("tiny.off", tetrahedron_off(1, false)));
  for (auto& v : tiny.vertices) v *= 1e-300;
  const auto problems = solid_surface_problems(analyze_mesh(tiny));
  EXPECT_NE(std::find(problems.begin(), problems.end(), "enclosing no volume"), problems.end());
  EXPECT_EQ(std::find(problems.begin(), problems.end(), "oriented inward"), problems.end());
}

}  // namespace
