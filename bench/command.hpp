#pragma once
// The subcommand registry of the cagebench program. Each cmd_*.cpp registers one subcommand with
// a static CommandRegistration; main() builds the CLI from the registry.

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace cagebench::cli {

// Exit codes of every subcommand (kExitCodesHelp says them in --help).
constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;
// The input was fine, but the command found no result of the kind it promises (synth: no
// certified cage; escape: no configuration to shake).
constexpr int kExitNoResult = 3;
inline constexpr const char* kExitCodesHelp =
    "Exit codes: 0 ok, 1 internal error, 2 bad input, 3 no result (synth: no certified cage; "
    "escape: no configuration to test).";

// A subcommand: `setup` adds its options to `app` and returns the function that runs it (called
// after parsing; returns the exit code).
struct Command {
  std::string name;
  std::string description;
  int order = 100;  // position in --help
  std::function<std::function<int()>(CLI::App& app)> setup;
};

std::vector<Command>& registry();

struct CommandRegistration {
  explicit CommandRegistration(Command command) { registry().push_back(std::move(command)); }
};

}  // namespace cagebench::cli
