#include "cagebench/bench/command_line.hpp"

#include "cagebench/base/content_store.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/base/printable.hpp"
#include "cagebench/bench/command.hpp"

#include <algorithm>
#include <iostream>
#include <map>
#include <memory>
#include <set>

#include <stdlib.h>

namespace cagebench::cli {

std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}

namespace {

// The commands that compute tet meshes, distance fields or skeletons (through the content store,
// base/content_store.hpp): they take --no-cache.
bool uses_content_store(const std::string& command) {
  static const std::set<std::string> names = {"info",  "necks",  "forks", "loops", "synth",
                                              "suite", "escape", "plan",  "render"};
  return names.count(command) > 0;
}

std::vector<Command> sorted_commands() {
  std::vector<Command> commands = registry();
  std::sort(commands.begin(), commands.end(), [](const Command& a, const Command& b) {
    return a.order != b.order ? a.order < b.order : a.name < b.name;
  });
  return commands;
}

// The program's command line with every subcommand added; `runners` receives each one's run
// function.
std::unique_ptr<CLI::App> make_app(std::map<CLI::App*, std::function<int()>>& runners) {
  auto app = std::make_unique<CLI::App>(
      "cagebench: finds necks and double forks of 3D objects, builds and certifies caging "
      "loops, synthesises PR2 gripper cages in Bullet and tests them.\n" +
      std::string(kExitCodesHelp));
  app->set_version_flag("--version", std::string("cagebench ") + CAGEBENCH_VERSION);
  app->require_subcommand(1);
  for (auto& command : sorted_commands()) {
    CLI::App* sub = app->add_subcommand(command.name, command.description);
    sub->footer(kExitCodesHelp);
    runners[sub] = command.setup(*sub);
    if (uses_content_store(command.name))
      sub->add_flag("--no-cache")
          ->description(
              "Compute mesh checks, tet meshes, distance fields and skeletons afresh, neither "
              "reading nor writing the cache (as CAGEBENCH_NO_CACHE=1; docs/cli.md, Cache)");
  }
  return app;
}

// Sets the default content store for the command `sub` when it uses one: none with --no-cache,
// else the one the environment names. A --no-cache also goes into the environment, for the
// processes the command starts.
void set_content_store(const CLI::App& sub) {
  if (!uses_content_store(sub.get_name())) return;
  if (sub.count("--no-cache") > 0) {
    ::setenv("CAGEBENCH_NO_CACHE", "1", 1);
    set_default_content_store(nullptr);
    return;
  }
  set_default_content_store(content_store_from_environment());
}

}  // namespace

int run_command_line(int argc, const char* const* argv) {
  std::map<CLI::App*, std::function<int()>> runners;
  const std::unique_ptr<CLI::App> app = make_app(runners);
  try {
    app->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app->exit(e);  // --help, --version
    std::cerr << "cagebench: " << cagebench::printable_text(e.what())
              << " (--help lists the options)\n";
    return kExitBadInput;
  }
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) {
        set_content_store(*sub);
        return run();
      }
  } catch (const cagebench::InputError& e) {
    std::cerr << "cagebench: " << cagebench::printable_text(e.what()) << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "cagebench: internal error: " << cagebench::printable_text(e.what()) << '\n';
    return kExitInternal;
  }
  return kExitInternal;
}

std::vector<std::pair<std::string, std::string>> command_list() {
  std::vector<std::pair<std::string, std::string>> list;
  for (const Command& command : sorted_commands())
    list.emplace_back(command.name, command.description);
  return list;
}

std::string command_help(const std::string& name) {
  std::map<CLI::App*, std::function<int()>> runners;
  const std::unique_ptr<CLI::App> app = make_app(runners);
  for (auto& [sub, run] : runners)
    if (sub->get_name() == name) return sub->help();
  return {};
}

}  // namespace cagebench::cli
