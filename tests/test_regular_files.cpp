// Only regular files are read: a FIFO, a directory or a device given as an input is refused at
// once with one line naming it (a FIFO would otherwise block the reader until a writer came).

#include "cli_runner.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/base/input_file.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/point_cloud.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>
#include <string>

namespace {

using cagebench::testing::fresh_temp_dir;
using cagebench::testing::run_cagebench;
using cagebench::testing::shell_quote;

std::string refusal(const std::function<void()>& read) {
  try {
    read();
  } catch (const cagebench::InputError& e) {
    return e.what();
  }
  return "";
}

struct Inputs {
  std::string dir, fifo, folder, mesh;
};

const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs i;
    i.dir = fresh_temp_dir("regular_files");
    i.fifo = i.dir + "/input.json";
    i.folder = i.dir + "/folder.off";
    i.mesh = i.dir + "/tetra.off";
    EXPECT_EQ(::mkfifo(i.fifo.c_str(), 0600), 0);
    std::filesystem::create_directory(i.folder);
    std::ofstream(i.mesh) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                             "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    return i;
  }();
  return in;
}

TEST(RegularFiles, TheSharedCheckNamesWhatTheFileIs) {
  EXPECT_EQ(cagebench::regular_file_size(inputs().mesh), std::filesystem::file_size(inputs().mesh));
  EXPECT_EQ(refusal([] { cagebench::regular_file_size(inputs().fifo); }),
            inputs().fifo + ": not a regular file (a FIFO)");
  EXPECT_EQ(refusal([] { cagebench::regular_file_size(inputs().folder, "--mesh"); }),
            "--mesh: not a regular file (a directory)");
  EXPECT_EQ(refusal([] { cagebench::regular_file_size("/dev/null"); }),
            "/dev/null: not a regular file (a device)");
  EXPECT_EQ(refusal([] { cagebench::regular_file_size(inputs().dir + "/missing.off"); }),
            inputs().dir + "/missing.off: no such file");
}

TEST(RegularFiles, ReadersRefuseAFifoWithoutOpeningIt) {
  EXPECT_NE(refusal([] { cagebench::read_json_file(inputs().fifo); }).find("(a FIFO)"),
            std::string::npos);
  const std::string fifo_mesh = inputs().dir + "/fifo.off";
  ASSERT_EQ(::mkfifo(fifo_mesh.c_str(), 0600), 0);
  EXPECT_NE(refusal([&] { cagebench::read_mesh(fifo_mesh); }).find("(a FIFO)"), std::string::npos);
  EXPECT_NE(refusal([] { cagebench::read_mesh(inputs().folder); }).find("(a directory)"),
            std::string::npos);
}

// Each input kind of the commands, given a FIFO: exit 2 and one line naming it.
TEST(RegularFiles, EveryCommandRefusesAFifoInput) {
  const std::string fifo = shell_quote(inputs().fifo), mesh = shell_quote(inputs().mesh);
  const std::string fifo_mesh = inputs().dir + "/cloud.xyz";
  ASSERT_EQ(::mkfifo(fifo_mesh.c_str(), 0600), 0);
  const std::string results = inputs().dir + "/results";
  std::filesystem::create_directory(results);
  ASSERT_EQ(::mkfifo((results + "/results.json").c_str(), 0600), 0);
  const std::vector<std::string> commands = {
      "necks " + fifo,  // a scene
      "info " + shell_quote(fifo_mesh),
      "verify --mesh " + mesh + " --loop " + fifo + " --neck " + fifo,
      "verify --mesh " + mesh + " --loop " + fifo + " --fork " + fifo,
      "suite " + fifo + " --out " + shell_quote(inputs().dir + "/out"),
      "table --compare " + shell_quote(results) + " " + shell_quote(results),
      "gripper " + fifo,
  };
  for (const std::string& command : commands) {
    const auto r = run_cagebench(command, 20);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.err;
    EXPECT_NE(r.err.find("not a regular file (a FIFO)"), std::string::npos) << command << "\n"
                                                                            << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << command << "\n" << r.err;
  }
}

}  // namespace
