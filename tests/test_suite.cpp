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
  EXPECT_TRUE(fs::exists(dir + "/cage_synthesis.csv"));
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
  const std::string synthesis = cagebench::read_file(dir + "/cage_synthesis.csv");
  EXPECT_EQ(std::count(synthesis.begin(), synthesis.end(), '\n'), 3);
  EXPECT_NE(synthesis.find("dumbbell,region,pr2,1,neck,1,1,"), std::string::npos) << synthesis;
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

// A unit cube as OFF text; `faces` of its 12 triangles (fewer: an open box).
std::string cube_off(int faces = 12) {
  std::string off = "OFF\n8 " + std::to_string(faces) + " 0\n";
  for (int i = 0; i < 8; ++i)
    off += std::to_string(i & 1) + " " + std::to_string((i >> 1) & 1) + " " +
           std::to_string((i >> 2) & 1) + "\n";
  const char* triangles[12] = {"0 2 1", "1 2 3", "4 5 6", "5 7 6", "0 1 4", "1 5 4",
                               "2 6 3", "3 6 7", "0 4 2", "2 4 6", "1 3 5", "3 7 5"};
  for (int f = 0; f < faces; ++f) off += std::string("3 ") + triangles[f] + "\n";
  return off;
}

// A folder of objects: two solid cubes (one a folder deeper), an open box refused with
// "repair": false, and a file the glob leaves out.
class FolderSuite : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = cagebench::testing::fresh_temp_dir("folder_suite");
    cagebench::write_file_atomic(root_ + "/models/solid/cube.off", cube_off());
    fs::create_directories(root_ + "/models/solid/sub");
    cagebench::write_file_atomic(root_ + "/models/solid/sub/block.off", cube_off());
    fs::create_directories(root_ + "/models/open");
    cagebench::write_file_atomic(root_ + "/models/open/lid.off", cube_off(10));
    cagebench::write_file_atomic(root_ + "/models/solid/notes.txt", "not a mesh\n");
    suite_ = write_suite("folder", "");
  }
  void TearDown() override { fs::remove_all(root_); }

  // A suite of the folder's objects, with `scenes` (a JSON array's elements) beside them.
  std::string write_suite(const std::string& name, const std::string& scenes) {
    const std::string path = root_ + "/" + name + ".suite.json";
    cagebench::write_file_atomic(
        path, std::string("{") + (scenes.empty() ? "" : "\"scenes\": [" + scenes + "], ") +
                  R"("objects": [
        {"glob": "models/solid/**/*.off", "fit": {"height": 0.1},
         "features": {"find": ["necks"], "cell_size": 0.01}},
        {"glob": "models/open/*.off", "repair": false,
         "features": {"find": ["necks"], "cell_size": 0.1}}],
      "stages": ["features"]})");
    return path;
  }

  cagebench::testing::CliResult suite(const std::string& file, const std::string& args) {
    return run_cagebench("suite " + file + " --quiet " + args);
  }

  std::string root_;
  std::string suite_;
};

TEST_F(FolderSuite, EveryMatchingFileIsAScene) {
  const std::string out = root_ + "/out";
  const auto r = suite(suite_, "--out " + out);
  // A refused object is a result, not a failure: the run exits 0.
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1 refused by the intake"), std::string::npos) << r.out;
  const auto results = nlohmann::json::parse(cagebench::read_file(out + "/results.json"));
  ASSERT_EQ(results["scenes"].size(), 3u);
  const auto& cube = results["scenes"][0];
  EXPECT_EQ(cube["scene"], "cube");
  EXPECT_EQ(cube["intake"]["kind"], "as is");
  EXPECT_EQ(cube["intake"]["format"], "off");
  EXPECT_EQ(cube["intake"]["hausdorff"], 0.0);
  EXPECT_TRUE(cube.contains("features"));
  EXPECT_EQ(results["scenes"][1]["scene"], "sub__block");
  const auto& lid = results["scenes"][2];
  EXPECT_EQ(lid["scene"], "lid");
  EXPECT_TRUE(lid["complete"].get<bool>());
  EXPECT_EQ(lid["intake"]["kind"], "refused");
  const std::string reason = lid["intake"]["reason"];
  EXPECT_NE(reason.find("lid.off"), std::string::npos) << reason;
  EXPECT_FALSE(lid.contains("features"));  // no stage ran
  EXPECT_FALSE(lid.contains("error"));
  const std::string necks = cagebench::read_file(out + "/necks.csv");
  EXPECT_NE(necks.find("\ncube,"), std::string::npos) << necks;
  EXPECT_NE(necks.find(",as is\n"), std::string::npos) << necks;
  EXPECT_NE(necks.find("\nlid,-,-,-,-,-,-,-,-,-,-,-,\"refused ("), std::string::npos) << necks;
  const std::string tables = cagebench::read_file(out + "/tables.md");
  EXPECT_NE(tables.find("### Refused objects\n\n- lid: "), std::string::npos) << tables;
  EXPECT_EQ(tables.find("### Errors"), std::string::npos) << tables;
}

TEST_F(FolderSuite, ShardsMergeAndAResumedRunKeepsWhatItHas) {
  ASSERT_EQ(suite(suite_, "--out " + root_ + "/all").exit_code, 0);
  const std::string reference = tables_without_timings(root_ + "/all");
  ASSERT_EQ(suite(suite_, "--out " + root_ + "/s0 --shard 0/2").exit_code, 0);
  ASSERT_EQ(suite(suite_, "--out " + root_ + "/s1 --shard 1/2").exit_code, 0);
  EXPECT_FALSE(fs::exists(root_ + "/s0/scenes/sub__block.json"));  // scene 1: shard 1
  const auto merged =
      run_cagebench("table " + root_ + "/s0 " + root_ + "/s1 --out " + root_ + "/merged");
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(tables_without_timings(root_ + "/merged"), reference);
  // Resuming shard 0's folder runs only scene 1; the refused object's result is kept too.
  const auto cube_time = fs::last_write_time(root_ + "/s0/scenes/cube.json");
  const auto lid_time = fs::last_write_time(root_ + "/s0/scenes/lid.json");
  ASSERT_EQ(suite(suite_, "--out " + root_ + "/s0 --resume").exit_code, 0);
  EXPECT_EQ(tables_without_timings(root_ + "/s0"), reference);
  EXPECT_EQ(fs::last_write_time(root_ + "/s0/scenes/cube.json"), cube_time);
  EXPECT_EQ(fs::last_write_time(root_ + "/s0/scenes/lid.json"), lid_time);
  // A changed object file is run again.
  cagebench::write_file_atomic(root_ + "/models/open/lid.off", cube_off());
  ASSERT_EQ(suite(suite_, "--out " + root_ + "/s0 --resume").exit_code, 0);
  const auto lid = nlohmann::json::parse(cagebench::read_file(root_ + "/s0/scenes/lid.json"));
  EXPECT_EQ(lid["intake"]["kind"], "as is");
}

TEST_F(FolderSuite, AFailedSceneStillGivesExitCodeOne) {
  const std::string with_failure = write_suite(
      "failing", R"({"name": "thick", "object": {"recipe": "dumbbell", "params": {"r": 0.2}}})");
  const auto r = suite(with_failure, "--out " + root_ + "/failing");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("1 refused by the intake"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 scenes failed"), std::string::npos) << r.out;
  const std::string tables = cagebench::read_file(root_ + "/failing/tables.md");
  EXPECT_NE(tables.find("### Errors\n\n- thick: "), std::string::npos) << tables;
  EXPECT_NE(tables.find("### Refused objects\n\n- lid: "), std::string::npos) << tables;
}

TEST_F(FolderSuite, AGlobWithoutMatchesIsBadInput) {
  const std::string path = root_ + "/none.suite.json";
  cagebench::write_file_atomic(path, R"({"objects": [{"glob": "models/**/*.stl"}]})");
  const auto r = suite(path, "--out " + root_ + "/none");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(path + ": objects[0].glob: no file matches \"models/**/*.stl\""),
            std::string::npos)
      << r.err;
}

}  // namespace

namespace {

// The gripper x object table of scenes/hands.suite.json (two dumbbells x the three packaged
// hands): its cells are what each scene's result file says of that hand, the table is
// byte-identical between runs, and `cagebench table` regenerates it from the stored results.
TEST(SuiteHands, TheGripperObjectTableIsWhatTheSceneResultsSay) {
  const std::string root = cagebench::testing::fresh_temp_dir("suite_hands");
  const std::string suite = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/hands.suite.json";
  for (const char* out : {"/a", "/b"}) {
    const auto r = run_cagebench("suite " + suite + " --quiet --jobs 1 --out " + root + out, 600);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string table = cagebench::read_file(root + "/a/gripper_x_object.csv");
  EXPECT_EQ(cagebench::read_file(root + "/b/gripper_x_object.csv"), table);
  const auto regenerated = run_cagebench("table " + root + "/a --out " + root + "/c");
  ASSERT_EQ(regenerated.exit_code, 0) << regenerated.err;
  EXPECT_EQ(cagebench::read_file(root + "/c/gripper_x_object.csv"), table);
  EXPECT_NE(cagebench::read_file(root + "/a/tables.md").find("### Gripper x object"),
            std::string::npos);

  const auto results = nlohmann::json::parse(cagebench::read_file(root + "/a/results.json"));
  const auto& hands = results["gripper_object"];
  EXPECT_EQ(hands["grippers"], nlohmann::json::array({"pr2", "parallel_jaw", "three_finger"}));
  ASSERT_EQ(hands["objects"].size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& row = hands["objects"][k];
    const auto& scene = results["scenes"][k];
    EXPECT_EQ(row["object"], scene["scene"]);
    const auto& methods = scene["synthesis"]["methods"];
    ASSERT_EQ(methods.size(), 3u);  // one method, three hands
    ASSERT_EQ(row["cells"].size(), 3u);
    for (std::size_t h = 0; h < 3; ++h) {
      const auto& m = methods[h];
      const auto& cell = row["cells"][h];
      EXPECT_EQ(cell["gripper"], m["gripper"]);
      EXPECT_EQ(cell["attempts"], m["attempts"]);
      const std::string outcome = m["caged"].get<bool>()            ? "certified"
                                  : m.value("ruled_out", false)     ? "ruled out"
                                  : m["candidates"].get<int>() == 0 ? "no candidate"
                                                                    : "failed";
      EXPECT_EQ(cell["outcome"], outcome) << row["object"] << " " << m["gripper"];
      if (!m["caged"].get<bool>()) {
        EXPECT_EQ(cell["reason"], m["failure_reason"]);
      }
    }
  }
  // Every hand cages the thin bar at the first attempt; the thick bar is ruled out for every
  // hand before any attempt.
  for (const auto& cell : hands["objects"][0]["cells"]) {
    EXPECT_EQ(cell["outcome"], "certified");
    EXPECT_EQ(cell["attempts"], 1);
  }
  for (const auto& cell : hands["objects"][1]["cells"]) {
    EXPECT_EQ(cell["outcome"], "ruled out");
    EXPECT_EQ(cell["attempts"], 0);
    EXPECT_NE(cell["reason"].get<std::string>().find("no window of the hand holds"),
              std::string::npos);
  }
  EXPECT_NE(table.find("dumbbell_thick,ruled out: neck epsilon 78.2 mm"), std::string::npos)
      << table;
  fs::remove_all(root);
}

}  // namespace
