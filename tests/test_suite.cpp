// The suite runner: same seed, same tables (timings aside); sharded-and-merged equals unsharded;
// an interrupted run resumed gives the same tables as an uninterrupted one.

#include "cagebench/base/atomic_file.hpp"
#include "cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using cagebench::testing::run_cagebench;

const std::string kSuite = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/quick.suite.json";

// The CSV tables of a result folder with their timing columns (headers ending in "ms") removed.
std::string tables_without_timings(const std::string& dir) {
  std::string all;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".csv") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    std::istringstream in(cagebench::read_file(file.string()));
    std::string line;
    std::vector<bool> keep;
    all += file.filename().string() + "\n";
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ls(line);
      std::string c;
      while (std::getline(ls, c, ',')) cells.push_back(c);
      if (keep.empty())
        for (const auto& h : cells)
          keep.push_back(!(h.size() >= 2 && h.compare(h.size() - 2, 2, "ms") == 0));
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (i < keep.size() && keep[i]) all += cells[i] + ",";
      all += "\n";
    }
  }
  return all;
}

std::string run(const std::string& args, const std::string& dir) {
  const auto r = run_cagebench("suite " + kSuite + " --quiet --out " + dir + " " + args, 600);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return tables_without_timings(dir);
}

class Suite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string(cagebench::testing::fresh_temp_dir("suite"));
    reference_ = new std::string(run("", *root_ + "/a"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
    delete reference_;
  }
  static std::string* root_;
  static std::string* reference_;
};
std::string* Suite::root_ = nullptr;
std::string* Suite::reference_ = nullptr;

TEST_F(Suite, WritesTablesImagesAndResults) {
  const std::string dir = *root_ + "/a";
  EXPECT_TRUE(fs::exists(dir + "/tables.md"));
  EXPECT_TRUE(fs::exists(dir + "/necks.csv"));
  EXPECT_TRUE(fs::exists(dir + "/images/dumbbell.png"));
  const auto results = nlohmann::json::parse(cagebench::read_file(dir + "/results.json"));
  ASSERT_EQ(results["scenes"].size(), 2u);
  EXPECT_FALSE(results["machine"]["cpu"].get<std::string>().empty());
  EXPECT_TRUE(results["versions"].contains("CGAL"));
  const auto& dumbbell = results["scenes"][0];
  EXPECT_EQ(dumbbell["scene"], "dumbbell");
  EXPECT_EQ(dumbbell["loops"]["loops"][0]["certificate"]["verdict"], "caged");
  EXPECT_NE(reference_->find("dumbbell"), std::string::npos);
  // Synthesis (both methods) and escape trials on the dumbbell only, as the suite asks.
  EXPECT_TRUE(fs::exists(dir + "/cage_synthesis_pr2.csv"));
  EXPECT_TRUE(fs::exists(dir + "/escape_trials.csv"));
  const auto& methods = dumbbell["synthesis"]["methods"];
  ASSERT_EQ(methods.size(), 2u);
  EXPECT_EQ(methods[0]["method"], "region");
  EXPECT_EQ(methods[1]["method"], "loop");
  for (const auto& m : methods) {
    EXPECT_TRUE(m["caged"].get<bool>());
    EXPECT_EQ(m["certificate"]["verdict"], "caged");
    EXPECT_EQ(m["success_rate"], 1.0);
    EXPECT_GE(m["attempts"].get<int>(), 1);
  }
  const auto& escape = dumbbell["escape"];
  EXPECT_EQ(escape["configuration"], "certified cage");
  EXPECT_EQ(escape["rigid"]["trials"], 2);
  EXPECT_EQ(escape["rigid"]["escapes"], 0);  // the certified cage holds the rigid dumbbell
  EXPECT_EQ(escape["deformable"]["trials"], 1);
  EXPECT_EQ(escape["control_rigid"]["trials"], 2);
  EXPECT_TRUE(dumbbell["images"]["grippers"].get<bool>());
  const auto& queen = results["scenes"][1];
  EXPECT_FALSE(queen.contains("synthesis"));
  EXPECT_FALSE(queen.contains("escape"));
  EXPECT_FALSE(queen["images"]["grippers"].get<bool>());
  // The synthesis table has one row per method, the escape table one row.
  const std::string synthesis = cagebench::read_file(dir + "/cage_synthesis_pr2.csv");
  EXPECT_EQ(std::count(synthesis.begin(), synthesis.end(), '\n'), 3);
  EXPECT_NE(synthesis.find("dumbbell,region,1,neck,1,1,"), std::string::npos) << synthesis;
}

TEST_F(Suite, SameSeedSameTables) {
  EXPECT_EQ(run("--jobs 1", *root_ + "/b"), *reference_);
}

TEST_F(Suite, ShardedAndMergedEqualsUnsharded) {
  run("--shard 0/2", *root_ + "/s0");
  run("--shard 1/2", *root_ + "/s1");
  const auto r =
      run_cagebench("table " + *root_ + "/s0 " + *root_ + "/s1 --out " + *root_ + "/merged");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(tables_without_timings(*root_ + "/merged"), *reference_);
}

TEST_F(Suite, InterruptedRunResumesToTheSameTables) {
  // An interrupted run: only the first scene's result was written.
  const std::string dir = *root_ + "/resumed";
  run("--shard 0/2", dir);
  const auto before = fs::last_write_time(dir + "/scenes/dumbbell.json");
  EXPECT_EQ(run("--resume", dir), *reference_);
  EXPECT_EQ(fs::last_write_time(dir + "/scenes/dumbbell.json"), before);  // kept, not rerun
  // A half-written result (no "complete") is run again.
  cagebench::write_file_atomic(dir + "/scenes/queen.json", "{\"scene\": \"queen\"}");
  EXPECT_EQ(run("--resume", dir), *reference_);
}

TEST_F(Suite, CompareAndBadInput) {
  const auto r = run_cagebench("table --compare " + *root_ + "/a " + *root_ + "/a");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("verdicts unchanged"), std::string::npos);
  EXPECT_NE(r.out.find("(x1)"), std::string::npos);
  EXPECT_EQ(run_cagebench("suite " + kSuite + " --out " + *root_ + "/x --shard 3/2").exit_code, 2);
  EXPECT_EQ(run_cagebench("suite missing.suite.json --out " + *root_ + "/x").exit_code, 2);
  EXPECT_EQ(run_cagebench("table " + *root_ + "/nothing-here").exit_code, 2);
  // A results.json of the wrong shape: exit 2 with one line naming the file and the field.
  fs::create_directories(*root_ + "/empty");
  cagebench::write_file_atomic(*root_ + "/empty/results.json", "{}");
  const auto empty = run_cagebench("table --compare " + *root_ + "/empty " + *root_ + "/a");
  EXPECT_EQ(empty.exit_code, 2) << empty.err;
  EXPECT_EQ(std::count(empty.err.begin(), empty.err.end(), '\n'), 1) << empty.err;
  EXPECT_NE(empty.err.find(*root_ + "/empty/results.json: scenes: missing"), std::string::npos)
      << empty.err;
  // Stage options are checked: a scene name the suite does not have, an unknown method.
  const std::string scenes = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/";
  const std::string bad = *root_ + "/bad.suite.json";
  cagebench::write_file_atomic(bad, "{\"scenes\": [\"" + scenes + "dumbbell.json\"], " +
                                        "\"synthesis\": {\"scenes\": [\"queen\"]}}");
  auto r2 = run_cagebench("suite " + bad + " --out " + *root_ + "/x");
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.err.find("synthesis.scenes[0]"), std::string::npos) << r2.err;
  cagebench::write_file_atomic(bad, "{\"scenes\": [\"" + scenes + "dumbbell.json\"], " +
                                        "\"synthesis\": {\"methods\": [\"grasp\"]}}");
  EXPECT_EQ(run_cagebench("suite " + bad + " --out " + *root_ + "/x").exit_code, 2);
}

}  // namespace
