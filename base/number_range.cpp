#include "cagebench/base/number_range.hpp"

#include "cagebench/base/printable.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <regex>

namespace cagebench {

namespace {

// An integer bound: decimal, or a power of two (less one) when that is how it reads best.
std::string bound_text(std::uint64_t n, bool negative) {
  if (negative && n == std::uint64_t(1) << 63) return "-2^63";
  if (!negative) {
    if (n == std::numeric_limits<std::uint64_t>::max()) return "2^64 - 1";
    if (n == static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      return "2^63 - 1";
    if (n >= (std::uint64_t(1) << 20) && (n & (n - 1)) == 0) {
      int power = 0;
      while ((std::uint64_t(1) << power) != n) ++power;
      return "2^" + std::to_string(power);
    }
  }
  std::string text = negative ? "-" : "";
  text += std::to_string(n);
  return text;
}

std::uint64_t magnitude_of(std::int64_t n) {
  return n < 0 ? std::uint64_t(0) - static_cast<std::uint64_t>(n) : static_cast<std::uint64_t>(n);
}

}  // namespace

bool NumberRange::contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool above = lower_open ? x > lower : x >= lower;
  const bool below = upper_open ? x < upper : x <= upper;
  return above && below;
}

std::string NumberRange::text() const {
  return std::string(lower_open ? "(" : "[") + number_text(lower) + ", " + number_text(upper) +
         (upper_open ? ")" : "]");
}

std::string NumberRange::refusal(std::string_view value) const {
  return "expected a number in " + text() + ", got " + given_value_text(value);
}

bool IntegerRange::contains(bool negative, std::uint64_t magnitude) const {
  if (also && negative == (*also < 0) && magnitude == magnitude_of(*also)) return true;
  const bool lower_negative = lower < 0;
  const std::uint64_t lower_magnitude = magnitude_of(lower);
  bool above;
  if (negative)
    above = lower_negative && magnitude <= lower_magnitude;
  else
    above = lower_negative || magnitude >= lower_magnitude;
  const bool below = negative || magnitude <= upper;
  return above && below;
}

bool IntegerRange::contains(std::int64_t n) const {
  return contains(n < 0, magnitude_of(n));
}

std::string IntegerRange::text() const {
  return also ? std::to_string(*also) + " or " + interval_text() : interval_text();
}

std::string IntegerRange::interval_text() const {
  std::string text = "[";
  text += bound_text(magnitude_of(lower), lower < 0);
  text += ", ";
  text += bound_text(upper, false);
  text += "]";
  return text;
}

std::string IntegerRange::refusal(std::string_view value) const {
  return std::string("expected ") + (also ? std::to_string(*also) + " or " : "") +
         "an integer in " + interval_text() + ", got " + given_value_text(value);
}

std::string number_text(double x, int digits) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", std::clamp(digits, 1, 17), x);
  std::string text = buffer;
  const std::size_t e = text.find('e');
  if (e == std::string::npos) return text;
  std::string mantissa = text.substr(0, e), exponent = text.substr(e + 1);
  const bool negative = !exponent.empty() && exponent[0] == '-';
  if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) exponent.erase(0, 1);
  while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
  return mantissa + "e" + (negative ? "-" : "") + exponent;
}

std::string percent_text(double fraction, int digits) {
  return number_text(100 * fraction, digits) + "%";
}

std::string count_text(std::size_t n, std::string_view noun) {
  std::string text = std::to_string(n) + " ";
  text += noun;
  if (n == 1) return text;
  constexpr std::string_view vertex = "vertex";
  if (noun.size() >= vertex.size() && noun.substr(noun.size() - vertex.size()) == vertex)
    return text.substr(0, text.size() - 2) + "ices";
  return text + "s";
}

std::string given_value_text(std::string_view text) {
  return printable_text(text, 24);
}

std::optional<double> parse_real(std::string_view text) {
  static const std::regex decimal(R"([+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?)");
  const std::string s(text);
  if (!std::regex_match(s, decimal)) return std::nullopt;
  return std::strtod(s.c_str(), nullptr);
}

std::optional<ParsedInteger> parse_integer(std::string_view text) {
  ParsedInteger n;
  if (!text.empty() && text.front() == '-') {
    n.negative = true;
    text.remove_prefix(1);
  }
  if (text.empty() || text.front() < '0' || text.front() > '9') return std::nullopt;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), n.magnitude);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  if (n.magnitude == 0) n.negative = false;
  return n;
}

}  // namespace cagebench
