#pragma once
// The subcommand registry of the cagebench program. Each cmd_*.cpp registers one subcommand with
// a static CommandRegistration; main() builds the CLI from the registry.

#include "cagebench/base/number_range.hpp"
#include "cagebench/bench/intake_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/bench/object_input.hpp"
#include "cagebench/bench/scene_synthesis.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>

#include <functional>
#include <optional>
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

// Numeric options: every one is checked by number_in (->check) or integer_in (->transform), which
// refuse NaN, infinities, text that is not a decimal number and values out of range with one line
// "--opt: expected a number in (0, 1e6], got nan", before the command does any work. --help
// shows the range after the type ("FLOAT:(0, 1e6]"), docs/cli.md lists every range.

// Indices into a file's lists (counts and seeds: kCountRange, kSeedRange, base/number_range.hpp).
inline const IntegerRange kIndexRange{0, 1000000, std::nullopt};

// A real-valued option's check: a finite decimal number in `range`.
inline CLI::Validator number_in(const NumberRange& range) {
  return CLI::Validator(
      [range](std::string& value) {
        const std::optional<double> x = parse_real(value);
        return x && range.contains(*x) ? std::string() : range.refusal(value);
      },
      range.text());
}

// An integer option's check, given with ->transform (which may rewrite the value; ->check may
// not): a decimal integer in `range`, handed on in plain decimal (the parser itself would read
// "010" as octal and clamp what does not fit).
inline CLI::Validator integer_in(const IntegerRange& range) {
  return CLI::Validator(
      [range](std::string& value) {
        const std::optional<ParsedInteger> n = parse_integer(value);
        if (!n || !range.contains(n->negative, n->magnitude)) return range.refusal(value);
        value = (n->negative ? "-" : "") + std::to_string(n->magnitude);
        return std::string();
      },
      range.text());
}

// --repair-tolerance, of every command that repairs.
inline constexpr NumberRange kRepairToleranceRange = closed_range(1e-9, 0.5);

// Adds --repair and --repair-tolerance, which fill `request`.
inline void add_repair_options(CLI::App& app, RepairRequest& request) {
  app.add_flag("--repair", request.repair,
               "Repair the object first when it is not solid (stitch, fill holes, join shells, "
               "wrap) and say what changed");
  app.add_option("--repair-tolerance", request.tolerance,
                 "With --repair: the farthest the repair may move the surface, as a fraction of "
                 "the bounding-box diagonal (default 0.01)")
      ->check(number_in(kRepairToleranceRange));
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
      ->transform(integer_in({1, 2, std::nullopt}));
  app.add_option("--synth-seed", request.seed,
                 "Scene synthesis: random seed (default: the scene's)")
      ->transform(integer_in(kSeedRange));
  app.add_option("--tries", request.tries_per_edge,
                 "Scene synthesis: approach directions per edge (default 50)")
      ->transform(integer_in(kCountRange));
}

// True when the command line gave any of the scene synthesis options (which only a scene uses:
// `escape` and `plan` refuse them beside given tools rather than ignore them).
inline bool scene_synthesis_options_given(const CLI::App& app) {
  for (const char* name : {"--method", "--hands", "--synth-seed", "--tries"})
    if (app.count(name) > 0) return true;
  return false;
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
