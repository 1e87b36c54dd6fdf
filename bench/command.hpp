#pragma once
// The subcommand registry of the cagebench program. Each cmd_*.cpp registers one subcommand with
// a static CommandRegistration; main() builds the CLI from the registry.

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace cagebench::cli {

// Exit codes of every subcommand.
constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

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
