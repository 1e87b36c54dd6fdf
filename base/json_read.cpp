#include "cagebench/base/json_read.hpp"

#include "cagebench/base/error.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cagebench {

namespace {

std::string quoted_list(const std::vector<std::string>& items, bool quote) {
  std::string list;
  for (const auto& item : items)
    list += (list.empty() ? "" : ", ") + (quote ? "\"" + item + "\"" : item);
  return list;
}

}  // namespace

JsonField::JsonField(const nlohmann::json& value, std::string file, std::string path)
    : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

void JsonField::fail(const std::string& problem) const {
  throw InputError(file_ + ": " + (path_.empty() ? "" : path_ + ": ") + problem);
}

void JsonField::fail_at(const std::string& key, const std::string& problem) const {
  throw InputError(file_ + ": " + child_path(key) + ": " + problem);
}

std::string JsonField::got() const {
  return given_value_text(value_->dump());
}

std::string JsonField::child_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool JsonField::has(const std::string& key) const {
  return value_->is_object() && value_->contains(key);
}

bool JsonField::is_object() const {
  return value_->is_object();
}

bool JsonField::is_array() const {
  return value_->is_array();
}

bool JsonField::is_string() const {
  return value_->is_string();
}

JsonField JsonField::member(const std::string& key) const {
  require_object();
  const auto it = value_->find(key);
  if (it == value_->end()) fail_at(key, "missing");
  return {*it, file_, child_path(key)};
}

std::optional<JsonField> JsonField::optional_member(const std::string& key) const {
  require_object();
  const auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return JsonField(*it, file_, child_path(key));
}

std::vector<std::string> JsonField::keys() const {
  require_object();
  std::vector<std::string> keys;
  for (const auto& item : value_->items()) keys.push_back(item.key());
  return keys;
}

JsonField JsonField::element(std::size_t i) const {
  require_array();
  const std::string path = path_ + "[" + std::to_string(i) + "]";
  if (i >= value_->size()) throw InputError(file_ + ": " + path + ": missing");
  return {(*value_)[i], file_, path};
}

std::vector<JsonField> JsonField::elements(bool non_empty) const {
  const std::size_t n = require_array(non_empty);
  std::vector<JsonField> items;
  for (std::size_t i = 0; i < n; ++i) items.push_back(element(i));
  return items;
}

void JsonField::require_object() const {
  if (!value_->is_object()) fail("expected an object");
}

void JsonField::require_object(const std::vector<std::string>& known) const {
  require_object();
  for (const auto& item : value_->items())
    if (std::find(known.begin(), known.end(), item.key()) == known.end())
      fail_at(item.key(), "unknown key (known: " + quoted_list(known, false) + ")");
}

std::size_t JsonField::require_array(bool non_empty) const {
  if (!value_->is_array()) fail("expected an array");
  if (non_empty && value_->empty()) fail("expected a non-empty array");
  return value_->size();
}

double JsonField::number() const {
  if (!value_->is_number()) fail("expected a number");
  const double x = value_->get<double>();
  if (!std::isfinite(x)) fail("expected a finite number");
  return x;
}

double JsonField::positive() const {
  const std::string expected = "expected a positive number, got " + got();
  if (!value_->is_number()) fail(expected);
  const double x = value_->get<double>();
  if (!(x > 0) || !std::isfinite(x)) fail(expected);
  return x;
}

double JsonField::number_in(const NumberRange& range) const {
  if (!value_->is_number() || !range.contains(value_->get<double>()))
    fail(range.refusal(value_->dump()));
  return value_->get<double>();
}

std::vector<double> JsonField::numbers(std::size_t count) const {
  if (!value_->is_array() || value_->size() != count)
    fail("expected " + std::to_string(count) + " numbers");
  std::vector<double> v;
  for (std::size_t i = 0; i < count; ++i) v.push_back(element(i).number());
  return v;
}

std::int64_t JsonField::integer() const {
  return integer_in(IntegerRange{
      std::numeric_limits<std::int64_t>::min(),
      static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()), std::nullopt});
}

std::int64_t JsonField::integer_in(const IntegerRange& range) const {
  // Above 2^63 - 1 the value is held unsigned; above 2^64 - 1 (or with a fraction) as a double.
  const bool fits = value_->is_number_integer() &&
                    (!value_->is_number_unsigned() ||
                     value_->get<std::uint64_t>() <=
                         static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()));
  if (!fits || !range.contains(value_->get<std::int64_t>())) fail(range.refusal(got()));
  return value_->get<std::int64_t>();
}

bool JsonField::boolean() const {
  if (!value_->is_boolean()) fail("expected true or false");
  return value_->get<bool>();
}

std::string JsonField::string() const {
  if (!value_->is_string()) fail("expected a string");
  return value_->get<std::string>();
}

std::string JsonField::non_empty_string() const {
  if (!value_->is_string() || value_->get_ref<const std::string&>().empty())
    fail("expected a non-empty string");
  return value_->get<std::string>();
}

std::string JsonField::one_of(const std::vector<std::string>& choices) const {
  const std::string s = string();
  if (std::find(choices.begin(), choices.end(), s) == choices.end())
    fail("expected one of " + quoted_list(choices, true) + " (got \"" + s + "\")");
  return s;
}

}  // namespace cagebench
