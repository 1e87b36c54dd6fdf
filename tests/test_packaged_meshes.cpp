// `cagebench info` over every packaged libcgal-demo mesh: each gets a report or one clear error
// line, none crashes; the meshes the scenes use are solid.

#include "cagebench/mesh/packaged.hpp"
#include "cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>

namespace {

using cagebench::testing::run_cagebench;
using cagebench::testing::shell_quote;

TEST(PackagedMeshes, EveryFileGetsAReportOrAClearError) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(cagebench::mesh_cache_dir()))
    if (entry.is_regular_file() && entry.path().filename().string()[0] != '.')
      files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_GT(files.size(), 100u) << "mesh cache " << cagebench::mesh_cache_dir() << " is incomplete";
  std::size_t reported = 0;
  for (const auto& file : files) {
    const auto r = run_cagebench("info --json " + shell_quote(file));
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 2) << file << " exit " << r.exit_code << "\n"
                                                      << r.err;
    if (r.exit_code == 0) {
      const auto j = nlohmann::json::parse(r.out);
      if (j.contains("points"))  // a point cloud
        EXPECT_GT(j["points"].get<std::size_t>(), 0u) << file;
      else
        EXPECT_GT(j["report"]["faces"].get<std::size_t>(), 0u) << file;
      ++reported;
    } else {
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << file << ": " << r.err;
      EXPECT_EQ(r.err.rfind("cagebench: ", 0), 0u) << r.err;
    }
  }
  EXPECT_GT(reported, 100u);
}

TEST(PackagedMeshes, SceneMeshesAreSolids) {
  for (const std::string name : {"bear.off", "elephant.off", "sphere.off"}) {
    const auto r = run_cagebench("info --json " + shell_quote(cagebench::packaged_mesh(name)));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(nlohmann::json::parse(r.out)["report"]["solid"]) << name;
  }
}

}  // namespace
