#pragma once
// Runs the cagebench program from tests and captures what it printed.

#include <sys/wait.h>

#include <unistd.h>
#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace cagebench::testing {

struct CliResult {
  int exit_code = -1;  // -1: did not exit normally (crash, signal)
  std::string out;
  std::string err;
};

// A folder for one test's files, emptied on creation.
inline std::string fresh_temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("cagebench_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `cagebench <args>` (args already shell-quoted where needed) with a time limit in seconds.
// Safe to call from several threads at once.
inline CliResult run_cagebench(const std::string& args, int timeout_seconds = 120) {
  static std::atomic<int> counter{0};
  const std::string err_path =
      std::filesystem::temp_directory_path() /
      ("cagebench_cli_err_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  const std::string command = "timeout " + std::to_string(timeout_seconds) + " " +
                              shell_quote(CAGEBENCH_BINARY) + " " + args + " 2>" +
                              shell_quote(err_path);
  CliResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  std::ifstream err(err_path);
  std::stringstream ss;
  ss << err.rdbuf();
  result.err = ss.str();
  std::filesystem::remove(err_path);
  return result;
}

}  // namespace cagebench::testing
