// `cagebench table`: regenerate result tables from suite result folders (merging shards), or
// compare two result folders.

#include "cagebench/base/error.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/suite.hpp"

#include <iostream>

namespace cagebench::cli::table_command {
namespace {

const CommandRegistration registration{Command{
    "table",
    "Merge suite result folders (shards) and regenerate their tables; --compare OLD NEW prints "
    "timing ratios and verdict changes.",
    90, [](CLI::App& app) {
      struct Options {
        std::vector<std::string> dirs;
        std::string out;
        bool compare = false;
      };
      auto o = std::make_shared<Options>();
      app.add_option("DIRS", o->dirs, "Result folders written by `cagebench suite`")->required();
      app.add_option("--out", o->out, "Write the merged tables here (default: the first folder)");
      app.add_flag(
          "--compare", o->compare,
          "Compare exactly two folders (OLD NEW): ratios of every timing, changes of every "
          "verdict");
      return [o]() {
        if (o->compare) {
          if (o->dirs.size() != 2) throw InputError("--compare takes exactly two folders: OLD NEW");
          std::cout << compare_results(o->dirs[0], o->dirs[1]);
          return kExitOk;
        }
        const std::string out = o->out.empty() ? o->dirs.front() : o->out;
        const std::size_t n = write_suite_tables(o->dirs, out);
        std::cout << "merged " << n << " scenes into " << out << " (tables.md, results.json)\n";
        return kExitOk;
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::table_command
