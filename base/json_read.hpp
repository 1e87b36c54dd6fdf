#pragma once
// Validating reads of JSON values. A JsonField is a value together with the file it came from
// and its field path inside that file ("object.pose.rotation", "joints[1].axis"); every mistake
// is an InputError "FILE: FIELD: problem", e.g. "scenes/x.json: object.scale: expected a positive
// number" (just "FILE: problem" for the whole document). No read touches a missing key or
// element: a missing key is "FILE: FIELD: missing". Numbers must be finite (a file with a number
// too large for a double, such as 1e400, is already refused by read_json_file); a refused value
// is quoted ("got -2"), shortened.

#include "cagebench/base/number_range.hpp"

#include <nlohmann/json_fwd.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cagebench {

class JsonField {
 public:
  // `value` must outlive the field and every field taken from it; `path` empty for the document.
  JsonField(const nlohmann::json& value, std::string file, std::string path = {});

  const nlohmann::json& value() const { return *value_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  // Throws InputError "FILE: FIELD: problem".
  [[noreturn]] void fail(const std::string& problem) const;
  // Throws InputError "FILE: FIELD.KEY: problem" (for a key that is absent or in the wrong place).
  [[noreturn]] void fail_at(const std::string& key, const std::string& problem) const;

  // True when the value is an object holding `key`.
  bool has(const std::string& key) const;
  // The value of `key`; fails "expected an object" for a non-object, "KEY: missing" when absent.
  JsonField member(const std::string& key) const;
  // The value of `key`, or nothing when absent; fails "expected an object" for a non-object.
  std::optional<JsonField> optional_member(const std::string& key) const;
  // The keys of an object, in the document's order; fails "expected an object" otherwise.
  std::vector<std::string> keys() const;
  // Element i of an array; fails "expected an array" or "[i]: missing".
  JsonField element(std::size_t i) const;
  // Every element of an array; fails "expected an array" (or "expected a non-empty array").
  std::vector<JsonField> elements(bool non_empty = false) const;

  // Requires an object; with `known`, also that every key is one of them ("KEY: unknown key
  // (known: ...)").
  void require_object() const;
  void require_object(const std::vector<std::string>& known) const;
  // Requires an array (non-empty when asked); returns its size.
  std::size_t require_array(bool non_empty = false) const;

  bool is_object() const;
  bool is_array() const;
  bool is_string() const;

  // A finite number.
  double number() const;
  // A finite number greater than 0 ("expected a positive number, got VALUE").
  double positive() const;
  // A number in `range` ("expected a number in (0, 1e6], got VALUE").
  double number_in(const NumberRange& range) const;
  // `count` finite numbers in an array ("expected COUNT numbers"; an element names itself).
  std::vector<double> numbers(std::size_t count) const;
  template <std::size_t N>
  std::array<double, N> numbers() const {
    const std::vector<double> v = numbers(N);
    std::array<double, N> a{};
    for (std::size_t i = 0; i < N; ++i) a[i] = v[i];
    return a;
  }
  // An integer (no fraction, no exponent) that fits in 64 signed bits ("expected an integer in
  // [-2^63, 2^63 - 1], got 1.5").
  std::int64_t integer() const;
  // An integer in `range` ("expected an integer in [8, 1024], got 5", "expected 0 or an integer
  // in [8, 1024], got 5"), as an option's refusal writes it.
  std::int64_t integer_in(const IntegerRange& range) const;
  bool boolean() const;
  std::string string() const;
  std::string non_empty_string() const;
  // A string equal to one of `choices` ("expected one of "a", "b" (got "c")").
  std::string one_of(const std::vector<std::string>& choices) const;

 private:
  std::string child_path(const std::string& key) const;
  std::string got() const;  // the value as the file writes it, shortened

  const nlohmann::json* value_;
  std::string file_;
  std::string path_;
};

}  // namespace cagebench
