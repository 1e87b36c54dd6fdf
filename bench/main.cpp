// cagebench: finds, proves and tests caging grasps of 3D objects.

#include "cagebench/base/error.hpp"
#include "cagebench/base/printable.hpp"
#include "cagebench/bench/command.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <regex>
#include <string>

namespace {

// The option parser's message with its long numbers (a range's limits written out in full, such
// as the largest double) shortened to 6 significant digits.
std::string shortened_numbers(const std::string& message) {
  static const std::regex long_number(R"([0-9]{13,}(\.[0-9]+)?|[0-9]+\.[0-9]{7,})");
  std::string out;
  auto at = message.cbegin();
  for (std::sregex_iterator it(message.begin(), message.end(), long_number), end; it != end; ++it) {
    out.append(at, (*it)[0].first);
    char number[32];
    std::snprintf(number, sizeof number, "%.6g", std::stod(it->str()));
    out += number;
    at = (*it)[0].second;
  }
  out.append(at, message.cend());
  return out;
}

}  // namespace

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
    std::cerr << "cagebench: " << cagebench::printable_text(shortened_numbers(e.what()))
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
