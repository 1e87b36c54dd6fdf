// `cagebench suite SUITE.json --out DIR`: every scene of a suite through its stages, in parallel,
// with result tables, images and one JSON file of every number.

#include "cagebench/base/error.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/pipeline.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/suite.hpp"

#include <iostream>

namespace cagebench::cli::suite_command {
namespace {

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
      app.add_option("--jobs", o->jobs, "Scenes run in parallel (default: the core count)")
          ->check(CLI::PositiveNumber);
      app.add_option("--shard", o->shard,
                     "K/N: run scenes K, K+N, K+2N, ... (0 <= K < N); merge shards with "
                     "`cagebench table`");
      app.add_flag("--resume", o->resume,
                   "Keep complete results of an earlier run with the same suite, scene and mesh "
                   "files; remove temporary files a killed run left");
      app.add_option("--repeat", o->repeat, "Timed work is repeated R times; timings are medians")
          ->check(CLI::PositiveNumber);
      app.add_flag("--quiet", o->quiet, "No progress output");
      return [o]() {
        SuiteRunOptions options;
        const auto slash = o->shard.find('/');
        try {
          if (slash == std::string::npos) throw std::invalid_argument("no slash");
          options.shard_index = std::stoi(o->shard.substr(0, slash));
          options.shard_count = std::stoi(o->shard.substr(slash + 1));
        } catch (const std::exception&) {
          throw InputError("--shard: expected K/N, e.g. 0/4, got '" + o->shard + "'");
        }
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
