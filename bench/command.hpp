#pragma once
// The subcommand registry of the cagebench program. Each cmd_*.cpp registers one subcommand with
// a static CommandRegistration; main() builds the CLI from the registry.

#include "cagebench/bench/intake_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/bench/object_input.hpp"
#include "cagebench/bench/scene_synthesis.hpp"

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

// The scene synthesis `escape` and `plan` run on a scene before testing its cage.
struct SceneSynthesisRequest {
  std::string method = "region";
  int hands = 0;           // 0: the scene's
  std::int64_t seed = -1;  // -1: the scene's
  int tries_per_edge = 50;
};

// Adds --method, --hands, --synth-seed and --tries, which fill `request`.
inline void add_scene_synthesis_options(CLI::App& app, SceneSynthesisRequest& request) {
  app.add_option("--method", request.method,
                 "Scene synthesis: region (Algorithms 5, 6) or loop (Algorithm 4)")
      ->check(CLI::IsMember(synthesis_method_names()));
  app.add_option("--hands", request.hands,
                 "Scene synthesis: 1 or 2 grippers (default: the scene's)")
      ->check(CLI::IsMember({1, 2}));
  app.add_option("--synth-seed", request.seed,
                 "Scene synthesis: random seed (default: the scene's)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--tries", request.tries_per_edge, "Scene synthesis: approach directions per edge")
      ->check(CLI::PositiveNumber);
}

// The synthesis options `request` asks for.
inline SceneSynthesisOptions scene_synthesis_options(const SceneSynthesisRequest& request) {
  SceneSynthesisOptions options;
  options.method = synthesis_method_from_string(request.method);
  options.hands = request.hands;
  options.seed = request.seed;
  options.tries_per_edge = request.tries_per_edge;
  return options;
}

// Prints how the object came in, when it was not used as is: a summary line and every step.
inline void print_intake(const ObjectInput& input) {
  if (input.intake.kind == IntakeKind::kAsIs) return;
  std::printf("intake: %s\n", intake_summary(input.intake, input.scene.has_value()).c_str());
  for (const auto& step : input.intake.steps) std::printf("  %s\n", step.c_str());
}

}  // namespace cagebench::cli
