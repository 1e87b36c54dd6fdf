#pragma once
// Reading JSON files.

#include <nlohmann/json_fwd.hpp>

#include <string>

namespace cagebench {

// Parses a JSON file; throws InputError "FILE: cannot open file" or "FILE: not valid JSON
// (parse error at ...)", also for a number too large for a double ("number overflow parsing
// '1e400'").
nlohmann::json read_json_file(const std::string& path);

}  // namespace cagebench
