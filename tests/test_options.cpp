// Every numeric option of every command, found in the commands' own --help (so that an option
// added later is walked too), given -1, 0, nan, inf, -inf and 1e308: each value is refused with
// exit code 2 and one line "cagebench: --opt: expected ... in RANGE, got VALUE" before any work,
// or it lies in the range --help shows and its meaning is stated here (and in --help); commands
// that are quick on a small object then run with it and succeed. Every range is in docs/cli.md.

#include "cagebench/base/error.hpp"
#include "cagebench/base/json_read.hpp"
#include "cagebench/base/number_range.hpp"
#include "cli_runner.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <limits>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace cagebench {
namespace {

using testing::CliResult;
using testing::fresh_temp_dir;
using testing::run_cagebench;
using testing::shell_quote;
namespace fs = std::filesystem;

const std::vector<std::string> kValues{"-1", "0", "nan", "inf", "-inf", "1e308"};

// An option the parser never knows: the parser reports it only after every option value passed
// its check, so a run with it shows whether a value was accepted without doing any work.
const std::string kUnknownOption = "--no-such-option";

int line_count(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

bool printable_line(const std::string& s) {
  if (s.empty() || s.back() != '\n') return false;
  return std::all_of(s.begin(), s.end() - 1,
                     [](unsigned char c) { return c >= 0x20 && c != 0x7f; });
}

// A range as --help writes it after the type: "[0, 1e6]", "(0, 1]", "0 or [8, 1024]",
// "[0, 2^63 - 1]".
struct HelpRange {
  std::optional<double> also;
  double lower = 0, upper = 0;
  bool lower_open = false, upper_open = false;

  bool contains(double x) const {
    if (also && x == *also) return true;
    return (lower_open ? x > lower : x >= lower) && (upper_open ? x < upper : x <= upper);
  }
};

double bound_value(std::string text) {
  static const std::regex power(R"(2\^([0-9]+)( - 1)?)");
  std::smatch m;
  if (std::regex_match(text, m, power)) return std::ldexp(1.0, std::stoi(m[1])) - (m[2].matched);
  return std::stod(text);
}

std::optional<HelpRange> parse_help_range(const std::string& text) {
  static const std::regex range(R"((?:(-?[0-9]+) or )?([\[(])([^,]+), ([^\])]+)([\])]))");
  std::smatch m;
  if (!std::regex_match(text, m, range)) return std::nullopt;
  HelpRange r;
  if (m[1].matched) r.also = std::stod(m[1]);
  r.lower_open = m[2] == "(";
  r.lower = bound_value(m[3]);
  r.upper = bound_value(m[4]);
  r.upper_open = m[5] == ")";
  return r;
}

// One option line of a command's --help (with its description, which may be on the next line).
struct HelpOption {
  std::string command, name, type, range, description;
};

std::vector<std::string> command_names() {
  const CliResult help = run_cagebench("--help");
  std::vector<std::string> names;
  std::istringstream in(help.out);
  bool listing = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("Subcommands:", 0) == 0) {
      listing = true;
      continue;
    }
    std::smatch m;
    if (listing && std::regex_search(line, m, std::regex(R"(^  ([a-z]+)\s)")))
      names.push_back(m[1]);
  }
  return names;
}

std::vector<HelpOption> help_options(const std::string& command) {
  const CliResult help = run_cagebench(command + " --help");
  std::vector<HelpOption> options;
  std::istringstream in(help.out);
  static const std::regex option_line(R"(^  (?:-[a-z],)?(--[a-z0-9-]+)(?: (.*))?$)");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_match(line, m, option_line)) {
      // "--name TYPE[:RANGE][ Excludes: ...][  description]"
      static const std::regex head(
          R"(^([A-Z/]+)(?::((?:-?[0-9]+ or )?[\[(][^\])]*[\])]|\S+))?(?: (?:Excludes|Needs): \S+)*)");
      HelpOption o{command, m[1], "", "", ""};
      const std::string rest = m[2];
      std::smatch h;
      std::string description = rest;
      if (std::regex_search(rest, h, head)) {
        o.type = h[1];
        o.range = h[2];
        description = h.suffix();
      }
      const std::size_t text = description.find_first_not_of(' ');
      if (text != std::string::npos) o.description = description.substr(text);
      options.push_back(o);
    } else if (!options.empty() && options.back().description.empty() &&
               line.rfind("    ", 0) == 0) {
      options.back().description = line.substr(line.find_first_not_of(' '));
    }
  }
  return options;
}

bool numeric_type(const std::string& type) {
  return type == "FLOAT" || type == "INT" || type == "UINT";
}

// What an accepted value means, as the option's --help says it (`meaning` is part of its
// description); `exit` and `message` what a quick run with it gives (commands with a run).
struct Meaning {
  Meaning(std::string command, std::string option, std::string value, std::string meaning,
          int exit = 0, std::string message = "")
      : command(std::move(command)),
        option(std::move(option)),
        value(std::move(value)),
        meaning(std::move(meaning)),
        exit(exit),
        message(std::move(message)) {}
  std::string command, option, value, meaning;
  int exit;
  std::string message;
};

const std::vector<Meaning> kMeanings{
    {"info", "--merge-tolerance", "0", "0 = identical"},
    {"object", "--resolution", "0", "0 = the recipe's own"},
    {"verify", "--index", "0", "0 = the first"},
    {"verify", "--loop-index", "0", "0 = the first"},
    {"verify", "--reach-tolerance", "0", "0 = default"},
    {"render", "--seed", "0", "synthesis seed"},
    {"render", "--escape-run", "0", "0 = the first"},
    {"forks", "--d", "0", "0: every fork"},
    {"forks", "--min-edge-length", "0", "0 = default"},
    {"loops", "--d", "0", "0: every neck"},
    {"handles", "--min-tunnel-size", "0", "0 = default: 2% of the bounding-box diagonal"},
    {"necks", "--d", "0", "0: every neck"},
    {"necks", "--min-persistence", "0", "0: every neck"},
    {"gripper", "--phi", "0", "within the gripper's finger range"},
    // Within [-pi, pi] but outside the PR2 gripper's finger range [0, 0.548]: refused by it.
    {"gripper", "--phi", "-1", "within the gripper's finger range", 2,
     "--phi: expected a number in [0, 0.548], got -1 (the finger range of pr2_gripper)"},
    {"gripper", "--gap", "0", "within the gripper's gap range"},
    {"escape", "--loop-index", "0", "0 = the first"},
    {"escape", "--seed", "0", "Global trial seed"},
    {"escape", "--replay", "0", "this trial seed"},
    {"escape", "--synth-seed", "0", "random seed"},
    {"escape", "--threshold", "0", "0 = default"},
    {"escape", "--force", "0", "0 = default"},
    {"escape", "--torque", "0", "0 = default"},
    {"escape", "--cell-size", "0", "0 = default"},
    {"plan", "--loop-index", "0", "0 = the first"},
    {"plan", "--wire-radius", "0", "0 = default"},
    {"plan", "--states", "0", "0: no bound"},
    {"plan", "--seed", "0", "Seed"},
    {"plan", "--step", "0", "0 = default"},
    {"plan", "--synth-seed", "0", "random seed"},
    {"synth", "--seed", "0", "Random seed"},
    {"synth", "--max-attempts", "0", "0: no bound"},
    {"suite", "--jobs", "0", "0 = default: the core count"},
};

const Meaning* meaning_of(const std::string& command, const std::string& option,
                          const std::string& value) {
  for (const Meaning& m : kMeanings)
    if (m.command == command && m.option == option && m.value == value) return &m;
  return nullptr;
}

class NumericOptions : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(fresh_temp_dir("options"));
    const std::string mesh = *dir_ + "/d.off", loops = *dir_ + "/loops.json";
    ASSERT_EQ(run_cagebench("object dumbbell --resolution 16 --out " + shell_quote(mesh)).exit_code,
              0);
    ASSERT_EQ(
        run_cagebench("loops " + shell_quote(mesh) + " --out " + shell_quote(loops)).exit_code, 0);
    // The quick commands and the arguments they run with on the small dumbbell (its necks and
    // loops in loops.json); the others are only parsed.
    quick_ = new std::map<std::string, std::string>{
        {"info", shell_quote(mesh) + " --repair"},
        {"object", "dumbbell"},
        {"necks", shell_quote(mesh)},
        {"forks", shell_quote(mesh)},
        {"loops", shell_quote(mesh)},
        {"gripper", ""},
        {"verify", "--mesh " + shell_quote(mesh) + " --loop " + shell_quote(loops) + " --neck " +
                       shell_quote(loops)}};
    for (const std::string& command : command_names())
      for (const HelpOption& o : help_options(command)) options_->push_back(o);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete quick_;
  }

  static std::string* dir_;
  static std::map<std::string, std::string>* quick_;
  static std::vector<HelpOption>* options_;
};
std::string* NumericOptions::dir_ = nullptr;
std::map<std::string, std::string>* NumericOptions::quick_ = nullptr;
std::vector<HelpOption>* NumericOptions::options_ = new std::vector<HelpOption>;

TEST_F(NumericOptions, EveryCommandAndNumericOptionIsFound) {
  std::set<std::string> commands;
  std::size_t numeric = 0;
  for (const HelpOption& o : *options_) {
    commands.insert(o.command);
    numeric += numeric_type(o.type);
  }
  for (const char* command : {"info", "gripper", "necks", "object", "forks", "loops", "escape",
                              "verify", "plan", "synth", "render", "suite", "table"})
    EXPECT_TRUE(commands.count(command)) << command;
  EXPECT_GE(numeric, 50u);
}

// Every numeric option shows its range in --help, and docs/cli.md lists it with that range.
TEST_F(NumericOptions, EveryRangeIsShownAndDocumented) {
  std::ifstream in(std::string(CAGEBENCH_SOURCE_DIR) + "/docs/cli.md");
  std::stringstream docs;
  docs << in.rdbuf();
  for (const HelpOption& o : *options_) {
    if (!numeric_type(o.type)) continue;
    EXPECT_TRUE(parse_help_range(o.range)) << o.command << " " << o.name << ": no range in --help";
    const std::string row = "| `" + o.command + "` | `" + o.name + "` | `" + o.range + "` |";
    EXPECT_NE(docs.str().find(row), std::string::npos) << "docs/cli.md lacks the row " << row;
  }
}

// `runs` argument lists, run a few at a time (each a process of its own); the results in order.
std::vector<CliResult> run_all(const std::vector<std::string>& runs, std::size_t at_once = 4) {
  std::vector<CliResult> results;
  for (std::size_t start = 0; start < runs.size(); start += at_once) {
    std::vector<std::future<CliResult>> batch;
    for (std::size_t i = start; i < std::min(start + at_once, runs.size()); ++i)
      batch.push_back(
          std::async(std::launch::async, [&runs, i] { return run_cagebench(runs[i]); }));
    for (auto& f : batch) results.push_back(f.get());
  }
  return results;
}

TEST_F(NumericOptions, BadValuesExit2WithOneLineAndGoodValuesKeepTheirMeaning) {
  struct Case {
    const HelpOption* option;
    std::string value;
    bool accepted;
  };
  std::vector<Case> cases;
  std::vector<std::string> args;
  for (const HelpOption& o : *options_) {
    if (!numeric_type(o.type)) continue;
    const std::optional<HelpRange> range = parse_help_range(o.range);
    if (!range) continue;  // reported by EveryRangeIsShownAndDocumented
    for (const std::string& value : kValues) {
      const bool number =
          o.type == "FLOAT" ? std::isfinite(std::stod(value)) : value == "-1" || value == "0";
      cases.push_back({&o, value, number && range->contains(std::stod(value))});
      args.push_back(o.command + " " + o.name + "=" + value + " " + kUnknownOption);
    }
  }
  const std::vector<CliResult> results = run_all(args);
  std::set<const Meaning*> used;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const CliResult& r = results[i];
    const HelpOption& o = *cases[i].option;
    const std::string& value = cases[i].value;
    const std::string what = o.command + " " + o.name + "=" + value;
    EXPECT_EQ(r.exit_code, 2) << what << ": " << r.err;
    EXPECT_EQ(line_count(r.err), 1) << what << ": " << r.err;
    EXPECT_TRUE(printable_line(r.err)) << what << ": " << r.err;
    const std::string refusal = "cagebench: " + o.name + ": expected ";
    if (!cases[i].accepted) {
      // "cagebench: --opt: expected a number in [0, 1e6], got -1 (--help lists the options)"
      EXPECT_EQ(r.err.rfind(refusal, 0), 0u) << what << ": " << r.err;
      const std::string interval = o.range.substr(o.range.find_first_of("[("));
      EXPECT_NE(r.err.find(interval + ", got " + value + " ("), std::string::npos)
          << what << ": " << r.err;
      continue;
    }
    // Accepted: the run stops at the unknown option (or a missing argument), not at the value.
    EXPECT_EQ(r.err.find(refusal), std::string::npos) << what << " refused: " << r.err;
    const Meaning* meaning = meaning_of(o.command, o.name, value);
    if (!meaning) {
      ADD_FAILURE() << what << " is accepted: state its meaning in kMeanings";
      continue;
    }
    used.insert(meaning);
    EXPECT_NE(o.description.find(meaning->meaning), std::string::npos)
        << what << ": --help does not say \"" << meaning->meaning << "\": " << o.description;
  }
  for (const Meaning& m : kMeanings)
    EXPECT_TRUE(used.count(&m)) << m.command << " " << m.option << "=" << m.value
                                << " is not an accepted value of a numeric option";
}

// The accepted values of the quick commands do what they mean: the command runs to its end.
TEST_F(NumericOptions, AcceptedValuesRunOnASmallObject) {
  std::vector<const Meaning*> cases;
  std::vector<std::string> args;
  for (const Meaning& m : kMeanings) {
    const auto quick = quick_->find(m.command);
    if (quick == quick_->end()) continue;
    cases.push_back(&m);
    args.push_back(m.command + " " + quick->second + " " + m.option + "=" + m.value);
  }
  EXPECT_GE(cases.size(), 10u);
  const std::vector<CliResult> results = run_all(args, 2);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Meaning& m = *cases[i];
    const CliResult& r = results[i];
    const std::string what = m.command + " " + m.option + "=" + m.value;
    EXPECT_EQ(r.exit_code, m.exit) << what << ": " << r.err;
    if (m.exit == 0) {
      EXPECT_FALSE(r.out.empty()) << what;
    } else {
      EXPECT_EQ(r.err, "cagebench: " + m.message + "\n") << what;
    }
  }
}

// The values found accepted or mishandled before: each is refused with the line shown, before
// the input is even read (the input files named here do not exist).
TEST(NumericOptionCases, EarlierMishandledValuesAreRefused) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"escape missing.json --threshold -1", "--threshold: expected a number in [0, 1e6], got -1"},
      {"escape missing.json --force nan", "--force: expected a number in [0, 1e6], got nan"},
      {"escape missing.json --cell-size -1", "--cell-size: expected a number in [0, 1e6], got -1"},
      {"necks missing.off --cell-size -1", "--cell-size: expected a number in (0, 1e6], got -1"},
      {"necks missing.off --cell-size nan", "--cell-size: expected a number in (0, 1e6], got nan"},
      {"necks missing.off --min-persistence nan",
       "--min-persistence: expected a number in [0, 1], got nan"},
      {"necks missing.off --d nan", "--d: expected a number in [0, 1e6], got nan"},
      {"synth missing.json --seed 18446744073709551616",
       "--seed: expected an integer in [0, 2^63 - 1], got 18446744073709551616"},
      {"synth missing.json --seed 9223372036854775808",
       "--seed: expected an integer in [0, 2^63 - 1], got 9223372036854775808"},
      {"escape missing.json --replay 18446744073709551616",
       "--replay: expected an integer in [0, 2^64 - 1], got 18446744073709551616"},
      {"plan missing.json --runs 0x10", "--runs: expected an integer in [1, 100000], got 0x10"},
      {"plan missing.json --time 1e400", "--time: expected a number in [0.001, 3600], got 1e400"},
      {"suite missing.json --out x --shard 0/1x",
       "--shard: expected K/N with 0 <= K < N <= 100000 (e.g. 0/4), got 0/1x"},
      {"suite missing.json --out x --shard 2/2",
       "--shard: expected K/N with 0 <= K < N <= 100000 (e.g. 0/4), got 2/2"},
      {"suite missing.json --out x --shard -1/2",
       "--shard: expected K/N with 0 <= K < N <= 100000 (e.g. 0/4), got -1/2"},
      {"gripper --phi nan", "--phi: expected a number in [-3.14159, 3.14159], got nan"},
      {"render missing.off --out x.png --width 12345678901234567890123456789",
       "--width: expected an integer in [16, 8192], got 123456789012345678901234..."},
  };
  std::vector<std::string> args;
  for (const auto& c : cases) args.push_back(c.first);
  const std::vector<CliResult> results = run_all(args);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(results[i].exit_code, 2) << cases[i].first;
    EXPECT_EQ(results[i].err, "cagebench: " + cases[i].second + " (--help lists the options)\n")
        << cases[i].first;
  }
  // Within range, an integer reads as decimal, never as octal: 010 is 10.
  const std::vector<CliResult> resolutions =
      run_all({"object dumbbell --json --resolution 010", "object dumbbell --json --resolution 10",
               "object dumbbell --json --resolution 8"});
  for (const CliResult& r : resolutions) ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(resolutions[0].out, resolutions[1].out);
  EXPECT_NE(resolutions[0].out, resolutions[2].out);
}

TEST(NumberRanges, TextsAndMembership) {
  EXPECT_EQ(above_up_to(0, 1e6).text(), "(0, 1e6]");
  EXPECT_EQ(closed_range(1e-9, 0.5).text(), "[1e-9, 0.5]");
  EXPECT_EQ(closed_range(-1.5, 1e308).text(), "[-1.5, 1e308]");
  EXPECT_EQ((IntegerRange{8, 1024, 0}).text(), "0 or [8, 1024]");
  EXPECT_EQ((IntegerRange{0, kLargestSeed, std::nullopt}).text(), "[0, 2^63 - 1]");
  EXPECT_EQ((IntegerRange{0, std::uint64_t(1) << 50, std::nullopt}).text(), "[0, 2^50]");
  EXPECT_EQ((IntegerRange{-5, 5, std::nullopt}).refusal("6"),
            "expected an integer in [-5, 5], got 6");
  EXPECT_EQ(above_up_to(0, 1).refusal("nan"), "expected a number in (0, 1], got nan");
  const NumberRange unit = above_up_to(0, 1);
  EXPECT_FALSE(unit.contains(0));
  EXPECT_TRUE(unit.contains(1));
  EXPECT_FALSE(unit.contains(std::nan("")));
  EXPECT_FALSE(closed_range(-1e308, 1e308).contains(HUGE_VAL));
  const IntegerRange small{-5, 5, 100};
  EXPECT_TRUE(small.contains(-5));
  EXPECT_FALSE(small.contains(-6));
  EXPECT_TRUE(small.contains(100));
  EXPECT_FALSE(small.contains(6));
  EXPECT_TRUE(
      (IntegerRange{0, ~std::uint64_t(0), std::nullopt}).contains(false, ~std::uint64_t(0)));
}

// The one number format of every message: short exponents, trailing zeros dropped, long numbers
// cut to their significant digits.
TEST(NumberRanges, NumberTextIsShortAndTheSameEverywhere) {
  EXPECT_EQ(number_text(0.5), "0.5");
  EXPECT_EQ(number_text(1e6), "1e6");
  EXPECT_EQ(number_text(1.5e-5), "1.5e-5");
  EXPECT_EQ(number_text(-2.5e-12), "-2.5e-12");
  EXPECT_EQ(number_text(1e308), "1e308");
  EXPECT_EQ(number_text(123456789), "1.23457e8");
  EXPECT_EQ(number_text(1.0 / 3), "0.333333");
  EXPECT_EQ(number_text(100), "100");
  EXPECT_EQ(number_text(std::pow(10.0, 300) * 1.7976931348623157), "1.79769e300");
  EXPECT_EQ(number_text(std::nan("")), "nan");
  EXPECT_EQ(number_text(HUGE_VAL), "inf");
  EXPECT_EQ(number_text(0.0021, 3), "0.0021");
  EXPECT_EQ(number_text(1234.5678, 4), "1235");
  EXPECT_EQ(number_text(12345.678, 3), "1.23e4");
  EXPECT_EQ(number_text(0.5, 0), "0.5");                  // at least 1 digit
  EXPECT_EQ(number_text(0.1, 40), number_text(0.1, 17));  // at most 17
  EXPECT_EQ(percent_text(0.125), "12.5%");
  EXPECT_EQ(percent_text(0.0038, 2), "0.38%");
  EXPECT_EQ(percent_text(1e-9), "1e-7%");
  EXPECT_EQ(count_text(1, "face"), "1 face");
  EXPECT_EQ(count_text(0, "hole"), "0 holes");
  EXPECT_EQ(count_text(3, "pair"), "3 pairs");
  EXPECT_EQ(count_text(1, "vertex"), "1 vertex");
  EXPECT_EQ(count_text(2, "non-manifold vertex"), "2 non-manifold vertices");
}

// A file's integers are refused as options are: "FILE: FIELD: expected an integer in RANGE, got
// VALUE", for a fraction, a string, a number above 2^63 - 1 or above 2^64 alike.
TEST(NumberRanges, JsonIntegersAreRefusedLikeOptions) {
  const nlohmann::json j = nlohmann::json::parse(
      R"({"fraction": 1.5, "above": 9223372036854775808, "lowest": -9223372036854775808,
          "text": "7", "huge": 18446744073709551616, "count": -1, "five": 5})");
  const JsonField root(j, "f.json");
  auto refusal = [&](const std::function<void()>& read) {
    try {
      read();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string all = "expected an integer in [-2^63, 2^63 - 1], got ";
  EXPECT_EQ(refusal([&] { root.member("fraction").integer(); }),
            "f.json: fraction: " + all + "1.5");
  EXPECT_EQ(refusal([&] { root.member("above").integer(); }),
            "f.json: above: " + all + "9223372036854775808");
  EXPECT_EQ(refusal([&] { root.member("text").integer(); }), "f.json: text: " + all + "\"7\"");
  EXPECT_EQ(refusal([&] { root.member("huge").integer(); }),
            "f.json: huge: " + all + "1.8446744073709552e+19");
  EXPECT_EQ(root.member("lowest").integer(), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(refusal([&] {
              root.member("count").integer_in(IntegerRange{1, 100000, 0});
            }),
            "f.json: count: expected 0 or an integer in [1, 100000], got -1");
  EXPECT_EQ(refusal([&] { root.member("above").integer_in(kSeedRange); }),
            "f.json: above: expected an integer in [0, 2^63 - 1], got 9223372036854775808");
  EXPECT_EQ(root.member("five").integer_in(kCountRange), 5);
}

TEST(NumberRanges, ParsingIsWholeAndDecimal) {
  EXPECT_EQ(parse_real("2.5"), 2.5);
  EXPECT_EQ(parse_real("-1e-3"), -1e-3);
  EXPECT_EQ(parse_real(".5"), 0.5);
  for (const char* bad : {"", " 1", "1 ", "nan", "inf", "-inf", "0x10", "1e", "1,5", "--1"})
    EXPECT_FALSE(parse_real(bad)) << bad;
  EXPECT_TRUE(std::isinf(*parse_real("1e400")));
  const auto n = parse_integer("18446744073709551615");
  ASSERT_TRUE(n);
  EXPECT_EQ(n->magnitude, ~std::uint64_t(0));
  EXPECT_FALSE(parse_integer("18446744073709551616"));
  EXPECT_TRUE(parse_integer("-7")->negative);
  EXPECT_FALSE(parse_integer("-0")->negative);
  for (const char* bad : {"", "-", "+1", "1.0", "1e3", "0x10", " 1", "1x"})
    EXPECT_FALSE(parse_integer(bad)) << bad;
  EXPECT_EQ(given_value_text(std::string(40, '9')), std::string(24, '9') + "...");
}

// Options a scene's synthesis decides are refused beside a scene (not silently ignored), and
// the scene synthesis options beside given tools.
TEST(NumericOptionCases, OptionsTheModeIgnoresAreRefused) {
  const std::string scene = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/dumbbell.json";
  const std::string mesh = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/missing.off";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"escape " + shell_quote(scene) + " --neck n.json",
       "escape: --neck is for tools given with --boxes, --grippers or --wire; a scene's cage, loop "
       "and "
       "kept feature come from its synthesis"},
      {"escape " + shell_quote(scene) + " --loop l.json",
       "escape: --loop is for tools given with --boxes, --grippers or --wire; a scene's cage, loop "
       "and "
       "kept feature come from its synthesis"},
      {"plan " + shell_quote(scene) + " --core --fork f.json",
       "plan: --fork is for tools given with --boxes, --grippers or --loop; a scene's cage and "
       "kept feature come from its synthesis"},
      {"escape " + shell_quote(mesh) + " --boxes b.json --synth-seed 3",
       "escape: --method, --hands, --synth-seed and --tries synthesise a scene's cage; not with "
       "--boxes, --grippers or --wire"},
      {"escape " + shell_quote(mesh) + " --wire w.json --loop l.json",
       "escape: --loop is not for --wire: the wire is its own loop and its control leaves half of "
       "it out"},
      {"plan " + shell_quote(mesh) + " --loop l.json --hands 2",
       "plan: --method, --hands, --synth-seed and --tries synthesise a scene's cage; not with "
       "--boxes, --grippers or --loop"},
  };
  for (const auto& [args, message] : cases) {
    const CliResult r = run_cagebench(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.err, "cagebench: " + message + "\n") << args;
  }
}

// Numbers in files go through the same ranges: "FILE: FIELD: expected a number in RANGE, got
// VALUE", exit code 2, nothing written.
TEST_F(NumericOptions, NumbersInFilesAreCheckedTheSameWay) {
  const std::string& dir = *dir_;
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string path = dir + "/" + name;
    std::ofstream(path) << text;
    return path;
  };
  const std::string mesh = dir + "/d.off", loops = dir + "/loops.json";
  const std::string neck =
      write("neck.json", R"({"path": [[0, 0, 0.05], [0, 0, 0.15]], "d": -1, "epsilon": -2})");
  const std::string necks =
      write("necks.json",
            R"({"necks": [{"path": [[0, 0, 0.05], [0, 0, 0.15]], "d": 0.02, "epsilon": 1e308}]})");
  const std::string fork =
      write("fork.json",
            R"({"p": [[0, 0, 0], [1, 0, 0]], "p_prime": [[0, 1, 0], [0, 0, 1]], "d": -0.5})");
  const std::string features =
      write("features.json", R"({"object": {"recipe": "dumbbell"}, "features": {"d": -1}})");
  const std::string cell =
      write("cell.json", R"({"object": {"recipe": "dumbbell"}, "features": {"cell_size": 1e308}})");
  const std::string wrap =
      write("wrap.json", R"({"object": {"mesh": "d.off", "wrap": {"alpha": 0}}})");
  const std::string seed = write("seed.json", R"({"object": {"recipe": "dumbbell"}, "seed": -3})");
  const std::string suite =
      write("bad.suite.json", R"({"scenes": ["good.json"], "escape": {"sim_time": 1e308}})");
  const std::string good_scene = write("good.json", R"({"object": {"recipe": "dumbbell"}})");
  const std::string planner_suite =
      write("planner.suite.json", R"({"scenes": ["good.json"], "planner": {"time": -1}})");
  const std::string poses =
      write("poses.json", R"({"grippers": [{"phi": 2, "palm": {"position": [0, 0, 0.1]}}]})");
  const std::string far_loop =
      write("far_loop.json", R"({"points": [[0, 0, 1e300], [0, 1, 0], [1, 0, 0]]})");
  const std::string out = dir + "/results";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"verify --mesh " + shell_quote(mesh) + " --loop " + shell_quote(loops) + " --neck " +
           shell_quote(neck),
       neck + ": d: expected a number in (0, 1e6], got -1"},
      {"verify --mesh " + shell_quote(mesh) + " --loop " + shell_quote(loops) + " --neck " +
           shell_quote(necks),
       necks + ": necks[0].epsilon: expected a number in [0, 1e6], got 1e+308"},
      {"verify --mesh " + shell_quote(mesh) + " --loop " + shell_quote(loops) + " --fork " +
           shell_quote(fork),
       fork + ": d: expected a number in [0, 1e6], got -0.5"},
      {"object " + shell_quote(features),
       features + ": features.d: expected a number in (0, 1e6], got -1"},
      {"object " + shell_quote(cell),
       cell + ": features.cell_size: expected a number in (0, 1e6], got 1e+308"},
      {"object " + shell_quote(wrap),
       wrap + ": object.wrap.alpha: expected a number in (0, 1e6], got 0"},
      {"object " + shell_quote(seed),
       seed + ": seed: expected an integer in [0, 2^63 - 1], got -3"},
      {"suite " + shell_quote(suite) + " --out " + shell_quote(out),
       suite + ": escape.sim_time: expected a number in (0, 3600], got 1e+308"},
      {"suite " + shell_quote(planner_suite) + " --out " + shell_quote(out),
       planner_suite + ": planner.time: expected a number in (0, 3600], got -1"},
      {"verify --mesh " + shell_quote(mesh) + " --loop " + shell_quote(far_loop) + " --neck " +
           shell_quote(loops),
       far_loop + ": points[0][2]: expected a number in [-1e6, 1e6], got 1e+300"},
      {"escape " + shell_quote(mesh) + " --grippers " + shell_quote(poses),
       poses + ": grippers[0].phi: expected a number in [0, 0.548], got 2"},
  };
  for (const auto& [args, message] : cases) {
    const CliResult r = run_cagebench(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(r.err, "cagebench: " + message + "\n") << args;
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace cagebench
