#include "cagebench/base/json_file.hpp"

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"

namespace cagebench {

using nlohmann::json;

json read_json_file(const std::string& path) {
  const std::string text = read_file(path);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
}

}  // namespace cagebench
