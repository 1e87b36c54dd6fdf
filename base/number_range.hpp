#pragma once
// The ranges numbers from users and files must lie in, written the same way in --help, in
// docs/cli.md and in every refusal: "expected a number in (0, 1e6], got nan". One definition of
// what a number is (finite, decimal text read whole) for option values and JSON fields alike.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace cagebench {

// An interval of finite real numbers; either end open or closed. Text "(0, 1e6]".
struct NumberRange {
  double lower = 0;
  double upper = 0;
  bool lower_open = false;
  bool upper_open = false;

  // True for a finite x inside the interval (never for NaN or an infinity).
  bool contains(double x) const;
  // "[0, 1]", "(0, 1e6]" (numbers as number_text writes them).
  std::string text() const;
  // "expected a number in RANGE, got VALUE" (VALUE as given, shortened).
  std::string refusal(std::string_view value) const;
};

// [lower, upper] and (lower, upper] and so on.
constexpr NumberRange closed_range(double lower, double upper) {
  return {lower, upper, false, false};
}
constexpr NumberRange above_up_to(double lower, double upper) {
  return {lower, upper, true, false};
}

// An interval of integers [lower, upper], and possibly one value outside it with a meaning of
// its own (such as 0 = a default). Text "[1, 100000]", "0 or [8, 1024]", "[0, 2^63 - 1]".
struct IntegerRange {
  std::int64_t lower = 0;
  std::uint64_t upper = 0;
  std::optional<std::int64_t> also;

  // True for an integer inside [lower, upper] or equal to `also`. `negative` with `magnitude`
  // gives the integer's sign and size (so that the whole 64-bit unsigned range fits).
  bool contains(bool negative, std::uint64_t magnitude) const;
  bool contains(std::int64_t n) const;
  std::string text() const;
  // "expected an integer in RANGE, got VALUE" ("expected 0 or an integer in [8, 1024], ...").
  std::string refusal(std::string_view value) const;

 private:
  std::string interval_text() const;  // "[8, 1024]", without `also`
};

// The largest length an option or a file gives (metres, or the object's own units where it says
// so), and the ranges of lengths that may be 0 and that must be positive.
inline constexpr double kLargestLength = 1e6;
inline constexpr NumberRange kLengthOrZero = closed_range(0, kLargestLength);
inline constexpr NumberRange kPositiveLength = above_up_to(0, kLargestLength);

// The largest value a seed may have: seeds are 64-bit signed integers in the files, so options
// take the same range.
inline constexpr std::uint64_t kLargestSeed = 9223372036854775807ull;  // 2^63 - 1
inline const IntegerRange kSeedRange{0, kLargestSeed, std::nullopt};

// Any integer a file may give for a size or an index: [0, 2^63 - 1].
inline const IntegerRange kNonNegativeInteger{0, kLargestSeed, std::nullopt};

// Counts of trials, runs, tries, in options and files alike.
inline const IntegerRange kCountRange{1, 100000, std::nullopt};

// How every message writes a number: `x` in at most `digits` significant digits (1 to 17),
// trailing zeros dropped, and a short exponent where one is needed: 0.5, 1e6 (never 1e+06),
// 1.5e-5, 1e308, -2.5, nan, inf. A 300-digit number is 1e300; 123456789 is 1.23457e8.
std::string number_text(double x, int digits = 6);

// A fraction as a percentage: 100 * fraction in number_text's format and "%": 0.125 -> "12.5%".
std::string percent_text(double fraction, int digits = 3);

// A count and its noun, in the plural unless the count is 1: "1 face", "3 faces",
// "2 vertices" (a noun ending in "vertex" takes "vertices").
std::string count_text(std::size_t n, std::string_view noun);

// A value as given, for a refusal: printable, and cut to its first 24 bytes ("...").
std::string given_value_text(std::string_view text);

// The number `text` writes in decimal or exponent notation ("2", "-0.5", "1e-3"), read whole
// (no space, no hexadecimal, no "nan" or "inf"), or nothing. A number too large for a double
// ("1e400") comes back as an infinity, which no range contains.
std::optional<double> parse_real(std::string_view text);

// A decimal integer: an optional '-' and digits only, whole, fitting in 64 bits unsigned
// magnitude; or nothing.
struct ParsedInteger {
  bool negative = false;
  std::uint64_t magnitude = 0;
};
std::optional<ParsedInteger> parse_integer(std::string_view text);

}  // namespace cagebench
