// `cagebench info` end to end: every supported format is read, and every kind of bad input gets
// one clear line on stderr and exit code 2, never a crash, a hang or a partial output file.

#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/procedural.hpp"
#include "cli_runner.hpp"

#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <assimp/Exporter.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

namespace {

using cagebench::testing::run_cagebench;
using cagebench::testing::shell_quote;

const std::string& dir() {
  static const std::string d = cagebench::testing::fresh_temp_dir("intake");
  return d;
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = dir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

const char* kCubeOff =
    "OFF\n8 12 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n"
    "3 0 2 1\n3 1 2 3\n3 4 5 6\n3 5 7 6\n3 0 1 4\n3 1 5 4\n"
    "3 2 6 3\n3 3 6 7\n3 0 4 2\n3 2 4 6\n3 1 3 5\n3 3 7 5\n";

// One line on stderr, exit 2.
void expect_bad_input(const std::string& path, const std::string& expected_words) {
  const auto r = run_cagebench("info " + shell_quote(path));
  EXPECT_EQ(r.exit_code, 2) << path << "\nstderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(expected_words), std::string::npos) << "stderr: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(IntakeCli, ReportsASolidCubeAsJson) {
  const auto r = run_cagebench("info --json " + shell_quote(write_text("cube.off", kCubeOff)));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["report"]["vertices"], 8);
  EXPECT_EQ(j["report"]["faces"], 12);
  EXPECT_EQ(j["report"]["components"], 1);
  EXPECT_TRUE(j["report"]["closed"]);
  EXPECT_TRUE(j["report"]["manifold"]);
  EXPECT_TRUE(j["report"]["outward"]);
  EXPECT_FALSE(j["report"]["self_intersecting"]);
  EXPECT_NEAR(j["report"]["volume"].get<double>(), 1.0, 1e-12);
}

TEST(IntakeCli, ReadsEveryFormatAssimpCanWrite) {
  // A unit cube exported by assimp as binary and ASCII STL, PLY, OBJ, COLLADA, glTF and GLB.
  const auto cube = cagebench::read_mesh(write_text("cube_src.off", kCubeOff));
  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene.mNumMaterials = 1;
  scene.mMeshes = new aiMesh* [1] { new aiMesh() };
  scene.mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mRootNode->mNumMeshes = 1;
  aiMesh* mesh = scene.mMeshes[0];
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  mesh->mNumVertices = static_cast<unsigned>(cube.vertices.size());
  mesh->mVertices = new aiVector3D[mesh->mNumVertices];
  for (unsigned i = 0; i < mesh->mNumVertices; ++i)
    mesh->mVertices[i] =
        aiVector3D(cube.vertices[i].x(), cube.vertices[i].y(), cube.vertices[i].z());
  mesh->mNumFaces = static_cast<unsigned>(cube.faces.size());
  mesh->mFaces = new aiFace[mesh->mNumFaces];
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    mesh->mFaces[f].mNumIndices = 3;
    mesh->mFaces[f].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k)
      mesh->mFaces[f].mIndices[k] = static_cast<unsigned>(cube.faces[f][k]);
  }
  Assimp::Exporter exporter;
  const std::vector<std::pair<std::string, std::string>> formats = {
      {"stlb", "cube_binary.stl"}, {"stl", "cube_ascii.stl"}, {"ply", "cube.ply"},
      {"plyb", "cube_binary.ply"}, {"obj", "cube.obj"},       {"collada", "cube.dae"},
      {"gltf2", "cube.gltf"},      {"glb2", "cube.glb"}};
  for (const auto& [id, name] : formats) {
    const std::string path = dir() + "/" + name;
    ASSERT_EQ(exporter.Export(&scene, id, path), AI_SUCCESS)
        << id << ": " << exporter.GetErrorString();
    const auto r = run_cagebench("info --json " + shell_quote(path));
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["report"]["vertices"], 8) << name;
    EXPECT_EQ(j["report"]["faces"], 12) << name;
    EXPECT_TRUE(j["report"]["solid"]) << name;
    EXPECT_NEAR(j["report"]["volume"].get<double>(), 1.0, 1e-6) << name;
  }
}

TEST(IntakeCli, MissingFile) {
  expect_bad_input(dir() + "/nope.off", "no such file");
}

TEST(IntakeCli, UnknownFormat) {
  expect_bad_input(write_text("points.abc", "0 0 0\n"), "unknown mesh format");
}

TEST(IntakeCli, EmptyFileAndEmptyMesh) {
  expect_bad_input(write_text("empty.off", ""), "empty");
  expect_bad_input(write_text("no_faces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), "empty mesh");
  expect_bad_input(write_text("nothing.obj", "# nothing here\n"), "");
}

TEST(IntakeCli, NanAndInfCoordinates) {
  expect_bad_input(write_text("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"),
                   "NaN or infinite");
  expect_bad_input(write_text("inf.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n"),
                   "NaN or infinite");
  expect_bad_input(write_text("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"),
                   "NaN or infinite");
  expect_bad_input(write_text("nan.stl",
                              "solid x\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\n"
                              "vertex nan 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
                              "endsolid x\n"),
                   "NaN or infinite");
  expect_bad_input(write_text("inf.ply",
                              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                              "property float y\nproperty float z\nelement face 1\n"
                              "property list uchar int vertex_indices\nend_header\n"
                              "0 0 0\n-inf 0 0\n0 1 0\n3 0 1 2\n"),
                   "NaN or infinite");
}

TEST(IntakeCli, HugeCoordinatesAreRefusedInMeshesAndClouds) {
  expect_bad_input(write_text("huge.off", "OFF\n3 1 0\n0 0 0\n1e300 0 0\n0 1 0\n3 0 1 2\n"),
                   "vertex 1 has a coordinate of magnitude 1e300");
  std::string cloud;
  for (int i = 0; i < 200; ++i) cloud += std::to_string(i) + " " + std::to_string(i % 7) + " 1\n";
  cloud += "0 -1e200 0\n";
  expect_bad_input(write_text("huge.xyz", cloud), "huge.xyz:201: '-1e200' is beyond the 1e100");
}

TEST(IntakeCli, SaysWhyAMeshIsNotUsableAsASolid) {
  const auto open = run_cagebench(
      "info " + shell_quote(write_text("open.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")));
  ASSERT_EQ(open.exit_code, 0) << open.err;
  EXPECT_NE(open.out.find("usable as a solid: no (open (3 boundary edges))"), std::string::npos)
      << open.out;
  // The cube with every face flipped: inward, and so named in the JSON too.
  std::string inward = kCubeOff;
  for (std::size_t at = inward.find("\n3 "); at != std::string::npos;
       at = inward.find("\n3 ", at + 1)) {
    const std::size_t end = inward.find('\n', at + 1);
    std::istringstream corners(inward.substr(at + 3, end - at - 3));
    int a = 0, b = 0, c = 0;
    corners >> a >> b >> c;
    inward.replace(at + 3, end - at - 3,
                   std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(b));
  }
  const auto r = run_cagebench("info --json " + shell_quote(write_text("inward.off", inward)));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["report"]["solid"]);
  EXPECT_EQ(j["report"]["problems"], nlohmann::json::array({"oriented inward"}));
  EXPECT_LT(j["report"]["volume"].get<double>(), 0);
}

TEST(IntakeCli, FaceIndicesOutOfRange) {
  expect_bad_input(write_text("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
                   "names vertex 7");
  expect_bad_input(write_text("negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
                   "names vertex -1");
  expect_bad_input(write_text("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"),
                   "names vertex 9");
  // An index beyond 64 bits is named as written, not as the clamped number.
  expect_bad_input(
      write_text("huge_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n"),
      "names vertex 99999999999999999999 of 3");
  expect_bad_input(write_text("binary_corner.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\x01\x02\n"),
                   "bad face corner '3\\x01\\x02'");
  expect_bad_input(write_text("range.ply",
                              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                              "property float y\nproperty float z\nelement face 1\n"
                              "property list uchar int vertex_indices\nend_header\n"
                              "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n"),
                   "out of range");
}

TEST(IntakeCli, TruncatedFiles) {
  // Binary STL announcing 12 triangles but holding 5 and a half.
  std::string stl(80, ' ');
  const std::uint32_t n = 12;
  stl.append(reinterpret_cast<const char*>(&n), 4);
  stl.append(5 * 50 + 25, '\0');
  expect_bad_input(write_text("truncated.stl", stl), "truncated binary STL");
  expect_bad_input(write_text("short.stl", std::string(40, '\x01')), "truncated binary STL");
  expect_bad_input(write_text("truncated.off", "OFF\n8 12 0\n0 0 0\n1 0 0\n"),
                   "header declares 8 vertices; the file's 23 bytes hold at most 4");
  expect_bad_input(write_text("cut.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n         \n"), "file ends");
}

TEST(IntakeCli, GarbageNeverCrashes) {
  std::string junk;
  for (int i = 0; i < 4096; ++i) junk.push_back(static_cast<char>((i * 7919 + 13) % 256));
  for (const std::string ext : {"stl", "ply", "obj", "glb", "gltf", "dae", "off"}) {
    const auto r = run_cagebench("info " + shell_quote(write_text("junk." + ext, junk)));
    EXPECT_EQ(r.exit_code, 2) << ext << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << ext << ": " << r.err;
  }
}

TEST(IntakeCli, TooManyFacesIsRefusedAtOnce) {
  expect_bad_input(write_text("huge.off", "OFF\n3 30000000 0\n0 0 0\n1 0 0\n0 1 0\n"),
                   "exceed the limit");
}

TEST(IntakeCli, TwoMillionFacesWork) {
  // A closed grid torus with 2,000,000 triangles, written as binary STL.
  const int n = 1000, m = 1000;
  std::vector<cagebench::Vec3> v;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, w = 2 * M_PI * j / m;
      v.emplace_back((1 + 0.3 * std::cos(w)) * std::cos(u), (1 + 0.3 * std::cos(w)) * std::sin(u),
                     0.3 * std::sin(w));
    }
  cagebench::SurfaceMesh torus;
  torus.vertices = v;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const int a = i * m + j, b = ((i + 1) % n) * m + j, c = ((i + 1) % n) * m + (j + 1) % m,
                d = i * m + (j + 1) % m;
      torus.faces.push_back({a, b, c});
      torus.faces.push_back({a, c, d});
    }
  const std::string path = dir() + "/big_torus.stl";
  cagebench::write_mesh(path, torus);
  const auto r = run_cagebench("info --json " + shell_quote(path), 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["report"]["faces"], 2000000);
  EXPECT_EQ(j["report"]["components"], 1);
  EXPECT_TRUE(j["report"]["closed"]);
  std::filesystem::remove(path);
}

TEST(IntakeCli, RepairSaysWhatItChangedAndWritesNothingOnBadInput) {
  // The cube with one face flipped, a duplicate face, a degenerate face and an unused vertex.
  const std::string messy =
      write_text("messy.off",
                 "OFF\n9 14 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n5 5 5\n"
                 "3 0 1 2\n3 1 2 3\n3 4 5 6\n3 5 7 6\n3 0 1 4\n3 1 5 4\n"
                 "3 2 6 3\n3 3 6 7\n3 0 4 2\n3 2 4 6\n3 1 3 5\n3 3 7 5\n3 3 7 5\n3 0 0 1\n");
  const std::string out = dir() + "/repaired.off";
  const auto r =
      run_cagebench("info --json --repair --out " + shell_quote(out) + " " + shell_quote(messy));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["report"]["solid"]);
  EXPECT_EQ(j["repair"]["removed_duplicate_faces"], 1);
  EXPECT_EQ(j["repair"]["removed_degenerate_faces"], 1);
  EXPECT_EQ(j["repair"]["removed_unused_vertices"], 1);
  EXPECT_EQ(j["repair"]["reoriented_faces"], 1);  // face 0 ran clockwise
  EXPECT_EQ(j["repair"]["changes"].size(), 4u);
  EXPECT_TRUE(j["repair"]["report"]["solid"]);
  ASSERT_TRUE(std::filesystem::exists(out));
  const auto again = run_cagebench("info --json " + shell_quote(out));
  EXPECT_TRUE(nlohmann::json::parse(again.out)["report"]["solid"]);

  const std::string never = dir() + "/never.off";
  const auto bad = run_cagebench("info --repair --out " + shell_quote(never) + " " +
                                 shell_quote(dir() + "/missing.off"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(never));
  const auto bad_ext = run_cagebench("info --repair --out " + shell_quote(dir() + "/x.xyz") + " " +
                                     shell_quote(messy));
  EXPECT_EQ(bad_ext.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir() + "/x.xyz"));
}

TEST(IntakeCli, HelpAndUsageErrors) {
  const auto help = run_cagebench("info --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--repair"), std::string::npos);
  EXPECT_NE(help.out.find("Exit codes"), std::string::npos);
  EXPECT_EQ(run_cagebench("info").exit_code, 2);
  EXPECT_EQ(run_cagebench("no-such-command").exit_code, 2);
  EXPECT_EQ(run_cagebench("info --merge-tolerance -1 x.off").exit_code, 2);
}

}  // namespace

TEST(IntakeCli, MessagesNeverPrintRawBytes) {
  // A binary STL whose header starts with "solid" (so that it passes for ASCII STL) and holds
  // terminal escape sequences and invalid UTF-8, cut short; and an OFF file whose first word is
  // binary.
  std::string stl = "solid \x1b[31mred\x1b[0m \xff\xfe\x01\x02";
  stl.resize(80, '\x07');
  stl.append("\x02\x00\x00\x00", 4);
  stl.append(30, '\x9b');
  const std::string off = "\x1b]0;title\x07OFF\n3 1 0\n";
  for (const auto& [name, bytes] : std::vector<std::pair<std::string, std::string>>{
           {"escapes.stl", stl}, {"escapes.off", off}}) {
    const auto r = run_cagebench("info " + shell_quote(write_text(name, bytes)));
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << name << ": " << r.err;
    for (std::size_t i = 0; i + 1 < r.err.size(); ++i) {
      const auto c = static_cast<unsigned char>(r.err[i]);
      EXPECT_TRUE(c >= 0x20 && c < 0x7f) << name << ": byte " << int(c) << " at " << i;
    }
  }
}

// Two interpenetrating procedural tori written as one mesh: closed, but self-intersecting.
std::string write_two_tori(const std::string& name) {
  cagebench::SurfaceMesh a = cagebench::make_procedural("torus", {}, 32).mesh;
  const cagebench::SurfaceMesh b = a;
  const int offset = static_cast<int>(a.vertices.size());
  for (const auto& p : b.vertices) a.vertices.emplace_back(p.x() + 0.05, p.z() + 0.02, p.y());
  for (const auto& f : b.faces) a.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  const std::string path = dir() + "/" + name;
  cagebench::write_mesh(path, a);
  return path;
}

TEST(IntakeCli, TheRepairSuggestionWorksWhenFollowed) {
  const std::string tori = write_two_tori("two_tori.off");
  const auto refused = run_cagebench("necks " + shell_quote(tori));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("self-intersecting"), std::string::npos) << refused.err;
  ASSERT_NE(refused.err.find("try --repair"), std::string::npos) << refused.err;

  const auto repaired = run_cagebench("necks --repair --json " + shell_quote(tori));
  ASSERT_EQ(repaired.exit_code, 0) << repaired.err;
  const auto j = nlohmann::json::parse(repaired.out);
  EXPECT_EQ(j["intake"]["kind"], "repaired");
  EXPECT_LT(j["intake"]["hausdorff_relative"].get<double>(), 1e-6);  // an exact union
  EXPECT_FALSE(j["necks"].empty());
}

TEST(IntakeCli, BadPointCloudsAreRefusedInOneLineAndNothingIsWritten) {
  std::string few, flat, nan;
  for (int i = 0; i < 99; ++i)
    few += std::to_string(i % 7) + " " + std::to_string(i % 5) + " " + std::to_string(i % 3) + "\n";
  for (int i = 0; i < 400; ++i)
    flat += std::to_string(0.01 * (i % 20)) + " " + std::to_string(0.01 * (i / 20)) + " 0.5\n";
  nan = flat + "0.1 nan 0.2\n";
  const std::string out = dir() + "/cloud_surface.off";
  for (const auto& [name, text, words] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"few.xyz", few, "99 points"},
           {"flat.xyz", flat, "plane"},
           {"nan.xyz", nan, ":401: 'nan'"}}) {
    const std::string cloud = write_text(name, text);
    const auto r =
        run_cagebench("info --repair --out " + shell_quote(out) + " " + shell_quote(cloud));
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << name << ": " << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << name << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << name;
    const auto necks = run_cagebench("necks " + shell_quote(cloud));
    EXPECT_EQ(necks.exit_code, 2) << name << ": " << necks.err;
  }
}
