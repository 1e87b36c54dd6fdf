// `cagebench table`: regenerate result tables from suite result folders (merging shards), compare
// two result folders, or sum the planner's agreement with the certificate over several suites.

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/suite.hpp"

#include <filesystem>
#include <iostream>

namespace cagebench::cli::table_command {
namespace {

const CommandRegistration registration{Command{
    "table",
    "Merge suite result folders (shards) and regenerate their tables; --compare OLD NEW prints "
    "timing ratios and verdict changes; --agreement sums the planner's escapes per verdict over "
    "several suites.",
    90, [](CLI::App& app) {
      struct Options {
        std::vector<std::string> dirs;
        std::string out;
        bool compare = false;
        bool agreement = false;
      };
      auto o = std::make_shared<Options>();
      app.add_option("DIRS", o->dirs, "Result folders written by `cagebench suite`")->required();
      app.add_option("--out", o->out, "Write the merged tables here (default: the first folder)");
      CLI::Option* compare = app.add_flag(
          "--compare", o->compare,
          "Compare exactly two folders (OLD NEW): ratios of every timing, changes of every "
          "verdict");
      app.add_flag("--agreement", o->agreement,
                   "One table over several suites' folders: per verdict (certified, opened "
                   "control, undecided), configurations with an escape found, planner escapes and "
                   "rigid trial escapes, per suite and over all; printed, and with --out written "
                   "as agreement.md and agreement.csv")
          ->excludes(compare);
      return [o]() {
        if (o->agreement) {
          std::vector<std::pair<std::string, std::vector<SceneResult>>> suites;
          for (const std::string& dir : o->dirs) {
            auto [name, scenes] = read_scene_results(dir);
            suites.emplace_back(name.empty() ? dir : name, std::move(scenes));
          }
          const Table table = agreement_table(suites);
          if (table.rows.empty())
            throw InputError(o->dirs.front() + ": no planner results" +
                             (o->dirs.size() > 1 ? " here nor in the other folders" : "") +
                             " (the suite's planner stage writes them)");
          std::cout << to_markdown(table);
          if (!o->out.empty()) {
            std::error_code ec;
            std::filesystem::create_directories(o->out, ec);
            if (!std::filesystem::is_directory(o->out))
              throw InputError("--out: cannot create the folder " + o->out);
            write_file_atomic(o->out + "/agreement.md", to_markdown(table));
            write_file_atomic(o->out + "/agreement.csv", to_csv(table));
            std::cout << "written to " << o->out << "/agreement.md and agreement.csv\n";
          }
          return kExitOk;
        }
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
