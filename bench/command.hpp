#pragma once
// The subcommand registry of the cagebench program. Each cmd_*.cpp registers one subcommand with
// a static CommandRegistration; main() builds the CLI from the registry.

#include "cagebench/bench/intake_json.hpp"
#include "cagebench/bench/object_input.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>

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

// Adds --repair and --repair-tolerance, which fill `request`.
inline void add_repair_options(CLI::App& app, RepairRequest& request) {
  app.add_flag("--repair", request.repair,
               "Repair the object first when it is not solid (stitch, fill holes, join shells, "
               "wrap) and say what changed");
  app.add_option("--repair-tolerance", request.tolerance,
                 "With --repair: the farthest the repair may move the surface, as a fraction of "
                 "the bounding-box diagonal (default 0.01)")
      ->check(CLI::Range(1e-9, 0.5));
}

// Prints how the object came in, when it was not used as is: a summary line and every step.
inline void print_intake(const ObjectInput& input) {
  if (input.intake.kind == IntakeKind::kAsIs) return;
  std::printf("intake: %s\n", intake_summary(input.intake, input.scene.has_value()).c_str());
  for (const auto& step : input.intake.steps) std::printf("  %s\n", step.c_str());
}

}  // namespace cagebench::cli
