// Bounded meshing: a cell size or a wrap alpha implying more than the documented limit is refused
// before any work (exit 2, one line naming the implied size, the limit and what to change), an
// object of any size is meshed like one of 1 m, and commands given a scene use its feature
// settings as the suite does, options overriding them.

#include "cli_runner.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/tet_mesh.hpp"
#include "cagebench/mesh/wrap.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace {

using cagebench::SurfaceMesh;
using cagebench::Vec3;
using cagebench::testing::fresh_temp_dir;
using cagebench::testing::run_cagebench;
using cagebench::testing::shell_quote;

SurfaceMesh cube(double side) {
  SurfaceMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back(side * Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

std::string refusal(const std::function<void()>& work) {
  try {
    work();
  } catch (const cagebench::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MeshLimits, TheCubeIsASolid) {
  EXPECT_TRUE(cagebench::is_solid_surface(cagebench::analyze_mesh(cube(1))));
}

TEST(MeshLimits, TheTetrahedraEstimateIsCloseToWhatTheMesherMakes) {
  const SurfaceMesh box = cube(1);
  const cagebench::TetMesh mesh = cagebench::tetrahedralize(box, {.cell_size = 0.1});
  const double estimate = cagebench::estimated_tetrahedra(box, 0.1);
  EXPECT_GT(static_cast<double>(mesh.tets.size()), 0.5 * estimate);
  EXPECT_LT(static_cast<double>(mesh.tets.size()), 1.5 * estimate);
}

TEST(MeshLimits, ATinyCellIsRefusedBeforeMeshingNamingTheLimit) {
  cagebench::TetOptions options;
  options.cell_size = 1e-5;
  options.cell_size_name = "--cell-size";
  const std::string message = refusal([&] { cagebench::tetrahedralize(cube(0.3), options); });
  EXPECT_EQ(message.rfind("--cell-size 1e-5 implies about ", 0), 0u) << message;
  EXPECT_NE(message.find("limit of 1e6"), std::string::npos) << message;
  EXPECT_NE(message.find("at least "), std::string::npos) << message;
  // The cell size the message proposes is accepted.
  const double smallest = std::stod(message.substr(message.rfind(' ') + 1));
  EXPECT_LE(cagebench::estimated_tetrahedra(cube(0.3), smallest), cagebench::kMaxTetrahedra);
}

TEST(MeshLimits, CagebenchMaxMemoryLowersTheLimit) {
  ::setenv("CAGEBENCH_MAX_MEMORY", "45000000", 1);  // 100,000 tetrahedra
  const double limit = cagebench::tetrahedra_limit();
  const std::string message =
      refusal([] { cagebench::tetrahedralize(cube(1), {.cell_size = 0.02}); });
  ::unsetenv("CAGEBENCH_MAX_MEMORY");
  EXPECT_EQ(limit, 100000);
  EXPECT_NE(message.find("CAGEBENCH_MAX_MEMORY=45000000"), std::string::npos) << message;
}

// Meshing is exact under scaling by a power of two: a cube of 2^-40 m (about 1e-12 m) or 2^20 m
// (about 1e6 m) gets the tetrahedra of the unit cube, its vertices scaled.
TEST(MeshLimits, AnObjectOfAnySizeIsMeshedLikeOneOfOneMetre) {
  const cagebench::TetMesh unit = cagebench::tetrahedralize(cube(1), {.cell_size = 0.2});
  for (int exponent : {-40, 20}) {
    const double side = std::ldexp(1.0, exponent);
    const cagebench::TetMesh scaled =
        cagebench::tetrahedralize(cube(side), {.cell_size = 0.2 * side});
    ASSERT_EQ(scaled.tets, unit.tets) << exponent;
    ASSERT_EQ(scaled.vertices.size(), unit.vertices.size());
    for (std::size_t i = 0; i < unit.vertices.size(); ++i)
      ASSERT_EQ(scaled.vertices[i], unit.vertices[i] * side) << exponent;
  }
}

TEST(MeshLimits, ATinyWrapAlphaIsRefusedBeforeWrapping) {
  const std::string message = refusal([] { cagebench::alpha_wrap(cube(0.3), 1e-5, 1e-6); });
  EXPECT_EQ(message.rfind("alpha wrap: alpha 1e-5 implies about ", 0), 0u) << message;
  EXPECT_NE(message.find("limit of 400000"), std::string::npos) << message;
  const SurfaceMesh wrapped = cagebench::alpha_wrap(cube(std::ldexp(1.0, -40)),
                                                    std::ldexp(0.1, -40), std::ldexp(0.01, -40));
  EXPECT_TRUE(cagebench::is_solid_surface(cagebench::analyze_mesh(wrapped)));
}

struct Files {
  std::string dir, mesh, tiny, scene;
};

const Files& files() {
  static const Files f = [] {
    Files out;
    out.dir = fresh_temp_dir("mesh_limits");
    out.mesh = out.dir + "/cube.off";
    out.tiny = out.dir + "/tiny.off";
    out.scene = out.dir + "/scene.json";
    cagebench::write_mesh(out.mesh, cube(0.3));
    SurfaceMesh tiny = cube(1e-12);
    cagebench::write_mesh(out.tiny, tiny);
    std::ofstream(out.scene) << nlohmann::json{
        {"name", "cube"},
        {"object", {{"mesh", out.mesh}}},
        {"features",
         {{"find", {"necks"}},
          {"d", 0.01},
          {"cell_size", 0.05}}}}.dump();
    return out;
  }();
  return f;
}

TEST(MeshLimits, NecksRefusesATinyCellSizeNamingTheOption) {
  const auto r = run_cagebench("necks " + shell_quote(files().mesh) + " --cell-size 1e-5", 20);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--cell-size 1e-5 implies about"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(MeshLimits, NecksOfATinyObjectEnds) {
  const auto r =
      run_cagebench("necks " + shell_quote(files().tiny) + " --json --cell-size 1e-13", 20);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["tets"].get<int>(), 1000);
  EXPECT_EQ(j["cell_size"].get<double>(), 1e-13);
  EXPECT_GT(j["max_distance"].get<double>(), 0.4e-12);  // the cube's inscribed radius, 0.5e-12
  EXPECT_LE(j["max_distance"].get<double>(), 0.5e-12);
}

TEST(MeshLimits, ASceneWithATinyWrapAlphaIsRefusedNamingTheField) {
  const std::string scene = files().dir + "/wrapped.json";
  std::ofstream(scene) << nlohmann::json{{"name", "wrapped"},
                                         {"object",
                                          {{"mesh", files().mesh}, {"wrap", {{"alpha", 1e-5}}}}}}
                              .dump();
  for (const std::string command : {"necks ", "object "}) {
    const auto r = run_cagebench(command + shell_quote(scene), 20);
    EXPECT_EQ(r.exit_code, 2) << command << r.err;
    EXPECT_NE(r.err.find("wrap.alpha"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("implies about"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(MeshLimits, NecksOfASceneUsesItsCellSizeAndDUnlessOptionsOverride) {
  auto r = run_cagebench("necks " + shell_quote(files().scene) + " --json", 20);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["cell_size"].get<double>(), 0.05);
  EXPECT_EQ(j["min_d"].get<double>(), 0.01);
  r = run_cagebench("necks " + shell_quote(files().scene) + " --json --cell-size 0.04 --d 0.02",
                    20);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["cell_size"].get<double>(), 0.04);
  EXPECT_EQ(j["min_d"].get<double>(), 0.02);
}

TEST(MeshLimits, ASceneWithATinyCellSizeIsRefusedNamingTheField) {
  const std::string scene = files().dir + "/fine.json";
  std::ofstream(scene) << nlohmann::json{{"name", "fine"},
                                         {"object", {{"mesh", files().mesh}}},
                                         {"features", {{"find", {"necks"}}, {"cell_size", 1e-5}}}}
                              .dump();
  const auto r = run_cagebench("necks " + shell_quote(scene), 20);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("features.cell_size 1e-5 implies about"), std::string::npos) << r.err;
}

}  // namespace
