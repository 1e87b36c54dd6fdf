// `cagebench handles` and `cagebench verify --handle` end to end: the report a user reads, the
// files verify takes back, and refusals of bad input.

#include "cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

namespace cagebench::testing {
namespace {

const std::string kScenes = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/";

// A loop file: a circle of `radius` about (x, y, z) in the xy-plane.
void write_circle(const std::string& path, double x, double y, double z, double radius) {
  nlohmann::json points = nlohmann::json::array();
  for (int i = 0; i < 96; ++i) {
    const double t = 2 * std::numbers::pi * i / 96;
    points.push_back({x + radius * std::cos(t), y + radius * std::sin(t), z});
  }
  std::ofstream(path) << nlohmann::json{{"points", points}}.dump();
}

TEST(HandlesCli, ReportsGenusKindsAndInteriorLoops) {
  const CliResult r =
      run_cagebench("handles " + shell_quote(kScenes + "two_rings.json") + " --json", 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["genus"], 2);
  EXPECT_EQ(j["handle_loops"], 2);
  EXPECT_EQ(j["tunnel_loops"], 2);
  ASSERT_EQ(j["handles"].size(), 2u);
  for (const auto& h : j["handles"]) EXPECT_TRUE(h["inside"].get<bool>());
  const CliResult text = run_cagebench("handles " + shell_quote(kScenes + "two_rings.json"), 300);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("genus 2"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("2 handle loops, 2 tunnel loops"), std::string::npos) << text.out;
}

// The household mug's handle: tube radius 4 mm, its centre circle's far point at
// (0.071, 0, 0.05), where the tube runs along z.
TEST(HandlesCli, VerifyCertifiesALoopThroughTheHandleAndRefusesOneBesideIt) {
  const std::string dir = fresh_temp_dir("handles_cli");
  const std::string mesh = dir + "/mug.off", report = dir + "/handles.json";
  ASSERT_EQ(run_cagebench("object " + shell_quote(kScenes + "mug_household.json") + " --out " +
                          shell_quote(mesh))
                .exit_code,
            0);
  const CliResult handles = run_cagebench(
      "handles " + shell_quote(mesh) + " --out " + shell_quote(report) + " --json", 300);
  ASSERT_EQ(handles.exit_code, 0) << handles.err;
  write_circle(dir + "/through.json", 0.071, 0, 0.05, 0.007);
  write_circle(dir + "/beside.json", 0.071, 0.02, 0.05, 0.007);
  const auto verify = [&](const std::string& loop) {
    return run_cagebench("verify --mesh " + shell_quote(mesh) + " --loop " +
                             shell_quote(dir + "/" + loop) + " --handle " + shell_quote(report) +
                             " --json",
                         300);
  };
  const CliResult through = verify("through.json");
  ASSERT_EQ(through.exit_code, 0) << through.err;
  const nlohmann::json caged = nlohmann::json::parse(through.out);
  EXPECT_EQ(caged["verdict"], "caged");
  EXPECT_EQ(caged["theorem"], "Handle linking");
  EXPECT_EQ(caged["feature"], "handle");
  EXPECT_EQ(std::abs(caged["lk"].get<int>()), 1);
  const CliResult beside = verify("beside.json");
  ASSERT_EQ(beside.exit_code, 0) << beside.err;
  const nlohmann::json refused = nlohmann::json::parse(beside.out);
  EXPECT_EQ(refused["verdict"], "undecided");
  EXPECT_EQ(refused["lk"], 0);
  std::filesystem::remove_all(dir);
}

TEST(HandlesCli, RefusesBadInputWithOneLine) {
  const std::string dir = fresh_temp_dir("handles_cli_bad");
  const std::string mesh = dir + "/torus.off";
  ASSERT_EQ(run_cagebench("object torus --out " + shell_quote(mesh)).exit_code, 0);
  write_circle(dir + "/loop.json", 0.08, 0, 0.02, 0.03);
  std::ofstream(dir + "/empty.json") << R"({"handles": []})";
  const CliResult no_entry = run_cagebench("verify --mesh " + shell_quote(mesh) + " --loop " +
                                           shell_quote(dir + "/loop.json") + " --handle " +
                                           shell_quote(dir + "/empty.json"));
  EXPECT_EQ(no_entry.exit_code, 2);
  EXPECT_NE(no_entry.err.find("empty.json: handles: has 0 entries, no entry 0"), std::string::npos)
      << no_entry.err;
  const CliResult two = run_cagebench("verify --mesh " + shell_quote(mesh) + " --loop " +
                                      shell_quote(dir + "/loop.json") + " --handle " +
                                      shell_quote(dir + "/empty.json") + " --neck " +
                                      shell_quote(dir + "/empty.json"));
  EXPECT_EQ(two.exit_code, 2);
  const CliResult negative =
      run_cagebench("handles " + shell_quote(mesh) + " --min-tunnel-size -1");
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_NE(negative.err.find("--min-tunnel-size"), std::string::npos) << negative.err;
  const CliResult help = run_cagebench("handles --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--min-tunnel-size"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cagebench::testing
