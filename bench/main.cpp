// cagebench: finds, proves and tests caging grasps of 3D objects.

#include "cagebench/base/error.hpp"
#include "cagebench/base/printable.hpp"
#include "cagebench/bench/command.hpp"

#include <algorithm>
#include <iostream>
#include <map>
#include <string>

namespace cagebench::cli {
std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace cagebench::cli

int main(int argc, char** argv) {
  using namespace cagebench::cli;
  CLI::App app{
      "cagebench: finds necks and double forks of 3D objects, builds and certifies caging "
      "loops, synthesises PR2 gripper cages in Bullet and tests them.\n" +
      std::string(kExitCodesHelp)};
  app.set_version_flag("--version", std::string("cagebench ") + CAGEBENCH_VERSION);
  app.require_subcommand(1);
  auto commands = registry();
  std::sort(commands.begin(), commands.end(), [](const Command& a, const Command& b) {
    return a.order != b.order ? a.order < b.order : a.name < b.name;
  });
  std::map<CLI::App*, std::function<int()>> runners;
  for (auto& command : commands) {
    CLI::App* sub = app.add_subcommand(command.name, command.description);
    sub->footer(kExitCodesHelp);
    runners[sub] = command.setup(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "cagebench: " << cagebench::printable_text(e.what())
              << " (--help lists the options)\n";
    return kExitBadInput;
  }
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return run();
  } catch (const cagebench::InputError& e) {
    std::cerr << "cagebench: " << cagebench::printable_text(e.what()) << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "cagebench: internal error: " << cagebench::printable_text(e.what()) << '\n';
    return kExitInternal;
  }
  return kExitInternal;
}
