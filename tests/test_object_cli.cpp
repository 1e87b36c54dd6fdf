// `cagebench object`: writes the procedural mesh and reports sizes and volume; bad input exits 2
// with one line and leaves no file behind.

#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"
#include "cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace cagebench {
namespace {

using testing::fresh_temp_dir;
using testing::run_cagebench;
using testing::shell_quote;
namespace fs = std::filesystem;

int line_count(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

TEST(ObjectCommand, WritesTheRecipeAndReportsItsSizes) {
  const std::string dir = fresh_temp_dir("object_cli");
  const std::string out = dir + "/dumbbell.off";
  const auto r = run_cagebench("object dumbbell --param r=0.012 --json --out " + shell_quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["recipe"], "dumbbell");
  EXPECT_EQ(j["sizes"]["neck_radius"], 0.012);
  EXPECT_EQ(j["params"]["R"], 0.05);
  EXPECT_TRUE(j["solid"]);
  EXPECT_LT(std::abs(j["volume_error"].get<double>()), 0.01);
  const SurfaceMesh mesh = read_mesh(out);
  EXPECT_EQ(mesh.faces.size(), j["faces"].get<std::size_t>());
  EXPECT_TRUE(is_solid_surface(analyze_mesh(mesh)));
  fs::remove_all(dir);
}

TEST(ObjectCommand, ScalesTheSizesOfAScene) {
  const std::string dir = fresh_temp_dir("object_cli_scene");
  const std::string scene = dir + "/big.json";
  std::ofstream(scene) << R"({"object": {"recipe": "queen", "scale": 2, "resolution": 32}})";
  const auto r = run_cagebench("object --json " + shell_quote(scene));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["recipe"], "queen");
  EXPECT_DOUBLE_EQ(j["sizes"]["waist_radius"].get<double>(), 0.032);
  EXPECT_LT(std::abs(j["volume_error"].get<double>()), 0.01);
  const auto text = run_cagebench(
      "object " + shell_quote(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/table.json"));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("leg_spacing_x=0.42"), std::string::npos) << text.out;
  fs::remove_all(dir);
}

TEST(ObjectCommand, ListsTheRecipes) {
  const auto r = run_cagebench("object --list");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(line_count(r.out), 12);
  EXPECT_NE(r.out.find("dumbbell: L=0.1 R=0.05 r=0.015"), std::string::npos) << r.out;
}

TEST(ObjectCommand, BadInputIsOneLineAndExitTwo) {
  const std::string dir = fresh_temp_dir("object_cli_bad");
  const std::string scene = dir + "/bad.json";
  std::ofstream(scene) << R"({"object": {"recipe": "mug", "scale": 0}})";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"object teapot", "unknown procedural recipe 'teapot'"},
      {"object dumbbell --param r=wide", "--param r=wide: expected a number"},
      {"object dumbbell --param r", "--param r: expected KEY=VALUE"},
      {"object dumbbell --param q=1", "dumbbell: unknown parameter 'q'"},
      {"object dumbbell --param r=0.07", "dumbbell: r must be smaller than R"},
      {"object dumbbell --resolution 2",
       "--resolution: expected 0 or an integer in [8, 1024], got 2"},
      {"object " + shell_quote(scene),
       scene + ": object.scale: expected a number in (0, 1e6], got 0"},
      {"object dumbbell --out " + shell_quote(dir + "/d.xyz"), ""},
  };
  for (const auto& [args, message] : cases) {
    const auto r = run_cagebench(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(line_count(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/d.xyz"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cagebench
