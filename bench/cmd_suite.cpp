// `cagebench suite SUITE.json --out DIR`: every scene of a suite through its stages, in parallel,
// with result tables, images and one JSON file of every number.

#include "cagebench/base/error.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/pipeline.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/suite.hpp"

#include <iostream>
#include <optional>
#include <string_view>

namespace cagebench::cli::suite_command {
namespace {

// The most shards a suite is split into.
constexpr std::uint64_t kMostShards = 100000;

struct Shard {
  int index = 0;
  int count = 1;
};

// "K/N" with decimal K and N, 0 <= K < N <= kMostShards; nothing for anything else.
std::optional<Shard> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  const auto k = parse_integer(std::string_view(text).substr(0, slash));
  const auto n = parse_integer(std::string_view(text).substr(slash + 1));
  if (!k || !n || k->negative || n->negative || n->magnitude > kMostShards ||
      k->magnitude >= n->magnitude)
    return std::nullopt;
  return Shard{static_cast<int>(k->magnitude), static_cast<int>(n->magnitude)};
}

// --shard's check: "--shard: expected K/N with 0 <= K < N <= 100000 (e.g. 0/4), got 0/1x".
CLI::Validator shard_syntax() {
  return CLI::Validator(
      [](std::string& value) {
        return parse_shard(value)
                   ? std::string()
                   : "expected K/N with 0 <= K < N <= " + std::to_string(kMostShards) +
                         " (e.g. 0/4), got " + given_value_text(value);
      },
      "");
}

const CommandRegistration registration{Command{
    "suite",
    "Run a suite (scenes/*.suite.json) through its stages and write tables, images and "
    "results.json.",
    80, [](CLI::App& app) {
      struct Options {
        std::string suite;
        std::string out;
        int jobs = 0;
        std::string shard = "0/1";
        bool resume = false;
        int repeat = 1;
        bool quiet = false;
      };
      auto o = std::make_shared<Options>();
      app.add_option("SUITE", o->suite, "Suite file (scenes/README.md)")->required();
      app.add_option("--out", o->out, "Result folder (e.g. results/default)")->required();
      app.add_option("--jobs", o->jobs, "Scenes run in parallel (0 = default: the core count)")
          ->transform(integer_in({0, 1024, std::nullopt}));
      app.add_option("--shard", o->shard,
                     "K/N: run scenes K, K+N, K+2N, ... (0 <= K < N <= 100000); merge shards "
                     "with `cagebench table`")
          ->check(shard_syntax())
          ->type_name("K/N");
      app.add_flag("--resume", o->resume,
                   "Keep complete results of an earlier run with the same suite, scene and mesh "
                   "files; remove temporary files a killed run left");
      app.add_option("--repeat", o->repeat,
                     "Timed work is repeated R times; timings are medians (default 1)")
          ->transform(integer_in({1, 1000, std::nullopt}));
      app.add_flag("--quiet", o->quiet, "No progress output");
      return [o]() {
        SuiteRunOptions options;
        const Shard shard = *parse_shard(o->shard);  // checked while parsing
        options.shard_index = shard.index;
        options.shard_count = shard.count;
        options.out_dir = o->out;
        options.jobs = o->jobs;
        options.resume = o->resume;
        options.repeat = o->repeat;
        options.quiet = o->quiet;
        const Suite suite = load_suite(o->suite);
        const SuiteRunCounts counts = run_suite(suite, pipeline_stages(), options);
        std::cout << suite.name << ": results in " << o->out
                  << " (tables.md, results.json, images/)";
        if (counts.refused)
          std::cout << "; " << counts.refused << " refused by the intake (see tables.md)";
        if (counts.failed) std::cout << "; " << counts.failed << " scenes failed (see tables.md)";
        std::cout << '\n';
        // A refused object is a result (its row says why), not a failure of the run.
        return counts.failed ? kExitInternal : kExitOk;
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::suite_command
