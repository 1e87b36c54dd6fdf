#pragma once
// Result tables written as CSV and Markdown, with numbers formatted the same way every run.

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace cagebench::cli {

struct Table {
  std::string title;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

// A cell for a JSON value: numbers with up to `digits` significant digits (no exponent for
// ordinary magnitudes), booleans as yes/no, null/missing as "-".
std::string cell(const nlohmann::json& value, int digits = 4);

// RFC 4180 CSV: header line, then one line per row; cells with commas or quotes are quoted.
std::string to_csv(const Table& table);

// A GitHub-style Markdown table preceded by "### title".
std::string to_markdown(const Table& table);

}  // namespace cagebench::cli
