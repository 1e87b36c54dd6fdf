#pragma once
// Reading JSON files.

#include <nlohmann/json.hpp>

#include <string>

namespace cagebench {

// Parses a JSON file; throws InputError with the file name and the parser's message.
nlohmann::json read_json_file(const std::string& path);

}  // namespace cagebench
