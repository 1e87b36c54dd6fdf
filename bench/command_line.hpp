#pragma once
// The cagebench command line as a function: the program's main() and the Python module run the
// same parsing, checks and error reporting of the registered subcommands (bench/command.hpp).

#include <string>
#include <utility>
#include <vector>

namespace cagebench::cli {

// Parses argv (argv[0] is the program's name) against the registered subcommands and runs the
// one named. Writes what the command prints to stdout, an error as one line "cagebench: ..." to
// stderr, and returns the exit code (kExitOk, kExitInternal, kExitBadInput, kExitNoResult;
// --help and --version print and return 0).
int run_command_line(int argc, const char* const* argv);

// The registered subcommands in --help order: name and one-line description.
std::vector<std::pair<std::string, std::string>> command_list();

// The --help text of subcommand `name`; empty when there is no such subcommand.
std::string command_help(const std::string& name);

}  // namespace cagebench::cli
