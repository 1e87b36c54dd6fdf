// Safe writing: files appear whole, only regular files are replaced, links are followed and kept,
// nothing is written outside --out or over an input, --resume sees changed meshes and removes
// what a killed run left.

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"
#include "cli_runner.hpp"

#include <sys/stat.h>

#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using cagebench::InputError;
using cagebench::read_file;
using cagebench::write_file_atomic;
using cagebench::testing::run_cagebench;
using cagebench::testing::shell_quote;

// A closed unit cube: solid, and every command on it takes milliseconds.
const std::string kCube =
    "OFF\n8 12 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n3 0 2 1\n3 1 2 3\n"
    "3 4 5 6\n3 5 7 6\n3 0 1 4\n3 1 5 4\n3 2 6 3\n3 3 6 7\n3 0 4 2\n3 2 4 6\n3 1 3 5\n3 3 7 5\n";

// The same cube, twice the size.
const std::string kCubeTwiceTheSize =
    "OFF\n8 12 0\n0 0 0\n2 0 0\n0 2 0\n2 2 0\n0 0 2\n2 0 2\n0 2 2\n2 2 2\n3 0 2 1\n3 1 2 3\n"
    "3 4 5 6\n3 5 7 6\n3 0 1 4\n3 1 5 4\n3 2 6 3\n3 3 6 7\n3 0 4 2\n3 2 4 6\n3 1 3 5\n3 3 7 5\n";

// A process id that no process has (above the largest pid_max Linux allows).
const std::string kDeadPid = "999999999";

class SafeWriting : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = cagebench::testing::fresh_temp_dir(
        std::string("safe_writing_") +
        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    cube_ = dir_ + "/cube.off";
    std::ofstream(cube_, std::ios::binary) << kCube;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes `text` to dir_/NAME and returns the path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  std::string fifo(const std::string& name) const {
    const std::string path = dir_ + "/" + name;
    EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0);
    return path;
  }

  std::string dir_;
  std::string cube_;
};

// One line on stderr, naming the problem.
void expect_one_line(const std::string& err) {
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

TEST_F(SafeWriting, WriteRefusesADirectoryAndAFifo) {
  const std::string folder = dir_ + "/folder";
  fs::create_directories(folder);
  EXPECT_THROW(write_file_atomic(folder, "x"), InputError);
  EXPECT_TRUE(fs::is_directory(folder));
  const std::string pipe = fifo("pipe");
  EXPECT_THROW(write_file_atomic(pipe, "x"), InputError);
  EXPECT_TRUE(fs::is_fifo(pipe));
  EXPECT_EQ(
      std::count_if(fs::directory_iterator(dir_), fs::directory_iterator(),
                    [](const auto& e) {
                      return cagebench::is_atomic_temporary_name(e.path().filename().string());
                    }),
      0);
}

TEST_F(SafeWriting, WriteFollowsASymlinkAndKeepsIt) {
  fs::create_directories(dir_ + "/real");
  const std::string target = write("real/target.json", "old\n");
  const std::string link = dir_ + "/link.json";
  fs::create_symlink("real/target.json", link);
  write_file_atomic(link, "new\n");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read_file(target), "new\n");
  // A link to nothing is refused, and stays as it was.
  const std::string dangling = dir_ + "/dangling.json";
  fs::create_symlink("missing.json", dangling);
  EXPECT_THROW(write_file_atomic(dangling, "x"), InputError);
  EXPECT_TRUE(fs::is_symlink(dangling));
  EXPECT_FALSE(fs::exists(dir_ + "/missing.json"));
}

TEST_F(SafeWriting, ReplacedFileKeepsItsPermissions) {
  const std::string path = write("report.json", "old\n");
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write);
  write_file_atomic(path, "new\n");
  EXPECT_EQ(read_file(path), "new\n");
  EXPECT_EQ(fs::status(path).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
}

TEST_F(SafeWriting, RemovesOnlyStaleTemporaryFiles) {
  const std::string stale = write("a.json.tmp." + kDeadPid, "half");
  const std::string running = write("b.json.tmp." + std::to_string(::getppid()), "half");
  const std::string result = write("c.json", "{}");
  const std::string other = write("d.tmp.notapid", "x");
  EXPECT_EQ(cagebench::remove_stale_temporary_files(dir_), 1u);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(running));  // its process may still rename it into place
  EXPECT_TRUE(fs::exists(result));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_EQ(cagebench::remove_stale_temporary_files(dir_ + "/missing"), 0u);
}

TEST_F(SafeWriting, InsideFolderIsDecidedOnNormalisedNames) {
  const std::string out = dir_ + "/out";
  EXPECT_NO_THROW(cagebench::require_inside_folder(out + "/scenes/x.json", out));
  EXPECT_NO_THROW(cagebench::require_inside_folder(out + "/./scenes/x.json", out + "/"));
  EXPECT_THROW(cagebench::require_inside_folder(out + "/scenes/../../x.json", out), InputError);
  EXPECT_THROW(cagebench::require_inside_folder(out + "/../out2/x.json", out), InputError);
  EXPECT_THROW(cagebench::require_inside_folder("/etc/x.json", out), InputError);
  EXPECT_THROW(cagebench::require_inside_folder(out, out), InputError);
}

TEST_F(SafeWriting, SuiteRefusesSceneNamesThatLeaveTheOutputFolder) {
  const std::string out = dir_ + "/deep/out";
  for (const std::string name : {"../x", "a/b", "..", "a\\\\b", "a\\u0000b", "a\\nb"}) {
    const std::string suite =
        write("bad.suite.json",
              R"({"scenes": [{"name": "fine", "object": {"mesh": "cube.off"}}, {"name": ")" + name +
                  R"(", "object": {"mesh": "cube.off"}}], "stages": ["features"]})");
    const auto r =
        run_cagebench("suite " + shell_quote(suite) + " --quiet --out " + shell_quote(out));
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find("bad.suite.json: scenes[1].name: "), std::string::npos) << r.err;
    expect_one_line(r.err);
    EXPECT_FALSE(fs::exists(out)) << name;  // refused at load: nothing written at all
    EXPECT_FALSE(fs::exists(dir_ + "/deep/x.json"));
    EXPECT_FALSE(fs::exists(dir_ + "/deep/out/x.json"));
  }
  // A scene file's own name is checked the same way.
  write("escaping.json", R"({"name": "../../escaped", "object": {"mesh": "cube.off"}})");
  const std::string suite = write("file.suite.json", R"({"scenes": ["escaping.json"]})");
  const auto r =
      run_cagebench("suite " + shell_quote(suite) + " --quiet --out " + shell_quote(out));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("escaping.json: name: "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/escaped.json"));
}

TEST_F(SafeWriting, OutThatIsAFifoOrADirectoryIsRefused) {
  const std::string pipe = fifo("report.json");
  const auto r = run_cagebench("forks " + shell_quote(cube_) + " --out " + shell_quote(pipe), 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("FIFO"), std::string::npos) << r.err;
  expect_one_line(r.err);
  EXPECT_TRUE(fs::is_fifo(pipe));
  fs::create_directories(dir_ + "/folder.off");
  const auto d = run_cagebench(
      "info " + shell_quote(cube_) + " --repair --out " + shell_quote(dir_ + "/folder.off"), 60);
  EXPECT_EQ(d.exit_code, 2) << d.err;
  expect_one_line(d.err);
  EXPECT_TRUE(fs::is_directory(dir_ + "/folder.off"));
  // necks --tetgen STEM writes STEM.node and STEM.ele: checked before the tetrahedra are made.
  fifo("tets.ele");
  const auto t =
      run_cagebench("necks " + shell_quote(cube_) + " --tetgen " + shell_quote(dir_ + "/tets"), 60);
  EXPECT_EQ(t.exit_code, 2) << t.err;
  EXPECT_NE(t.err.find("--tetgen: "), std::string::npos) << t.err;
  expect_one_line(t.err);
  EXPECT_TRUE(fs::is_fifo(dir_ + "/tets.ele"));
  EXPECT_FALSE(fs::exists(dir_ + "/tets.node"));
  // A suite's --out that is a FIFO is no folder to write into.
  const std::string suite = write("ok.suite.json",
                                  R"({"scenes": [{"name": "cube", "object": {"mesh": "cube.off"}}],
                                      "stages": ["features"]})");
  const auto s =
      run_cagebench("suite " + shell_quote(suite) + " --quiet --out " + shell_quote(pipe), 60);
  EXPECT_EQ(s.exit_code, 2) << s.err;
  expect_one_line(s.err);
  EXPECT_TRUE(fs::is_fifo(pipe));
}

TEST_F(SafeWriting, OutThatIsAnInputIsRefusedAndLeftUnchanged) {
  // The mesh given, spelt another way, and the mesh a scene names.
  const std::string scene = write("scene.json", R"({"object": {"mesh": "cube.off"}})");
  const std::string other_spelling = dir_ + "/./cube.off";
  const std::string link = dir_ + "/cube_link.off";
  fs::create_symlink("cube.off", link);
  for (const std::string& command :
       {"loops " + shell_quote(cube_) + " --out " + shell_quote(cube_),
        "forks " + shell_quote(cube_) + " --out " + shell_quote(other_spelling),
        "loops " + shell_quote(scene) + " --out " + shell_quote(cube_),
        "forks " + shell_quote(scene) + " --out " + shell_quote(scene),
        "info " + shell_quote(cube_) + " --repair --out " + shell_quote(link),
        "object " + shell_quote(scene) + " --out " + shell_quote(cube_),
        "render " + shell_quote(cube_) + " --out " + shell_quote(write("x.png", "png")) +
            " --neck " + shell_quote(dir_ + "/x.png")}) {
    const auto r = run_cagebench(command, 60);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.err;
    EXPECT_NE(r.err.find("is also an input"), std::string::npos) << command << "\n" << r.err;
    expect_one_line(r.err);
    EXPECT_EQ(read_file(cube_), kCube) << command;
    EXPECT_TRUE(fs::is_symlink(link));
  }
  EXPECT_EQ(read_file(scene), R"({"object": {"mesh": "cube.off"}})");
  EXPECT_EQ(read_file(dir_ + "/x.png"), "png");
}

TEST_F(SafeWriting, OutThatIsASymlinkIsFollowed) {
  fs::create_directories(dir_ + "/reports");
  const std::string target = write("reports/forks.json", "old\n");
  const std::string link = dir_ + "/forks.json";
  fs::create_symlink("reports/forks.json", link);
  const auto r = run_cagebench("forks " + shell_quote(cube_) + " --out " + shell_quote(link), 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(fs::read_symlink(link), "reports/forks.json");
  EXPECT_NE(read_file(target).find("\"forks\""), std::string::npos) << read_file(target);
}

TEST_F(SafeWriting, ResumeRerunsAChangedMeshAndRemovesStaleTemporaryFiles) {
  write("cube.json", R"({"name": "cube", "object": {"mesh": "cube.off"},
                          "features": {"find": ["forks"]}})");
  const std::string suite =
      write("resume.suite.json", R"({"scenes": ["cube.json"], "stages": ["features"]})");
  const std::string out = dir_ + "/out";
  const std::string run = "suite " + shell_quote(suite) + " --resume --out " + shell_quote(out);
  const auto first = run_cagebench(run);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string result = out + "/scenes/cube.json";
  ASSERT_TRUE(fs::exists(result));

  // What a run killed between write and rename leaves.
  fs::create_directories(out + "/images");
  const std::vector<std::string> stale = {out + "/scenes/x.json.tmp." + kDeadPid,
                                          out + "/images/x.png.tmp." + kDeadPid,
                                          out + "/tables.md.tmp." + kDeadPid};
  for (const auto& file : stale) std::ofstream(file) << "half";

  const auto unchanged = run_cagebench(run);
  ASSERT_EQ(unchanged.exit_code, 0) << unchanged.err;
  EXPECT_NE(unchanged.err.find("cube (kept)"), std::string::npos) << unchanged.err;
  for (const auto& file : stale) EXPECT_FALSE(fs::exists(file)) << file;

  // The same JSON, other mesh bytes (the cube twice the size): the scene runs again.
  std::ofstream(cube_, std::ios::binary) << kCubeTwiceTheSize;
  const std::string before = read_file(result);
  const auto changed = run_cagebench(run);
  ASSERT_EQ(changed.exit_code, 0) << changed.err;
  EXPECT_EQ(changed.err.find("(kept)"), std::string::npos) << changed.err;
  EXPECT_NE(read_file(result), before);
}

}  // namespace
