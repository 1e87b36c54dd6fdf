#include "cagebench/base/json_file.hpp"

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"

#include <nlohmann/json.hpp>

namespace cagebench {

using nlohmann::json;

json read_json_file(const std::string& path) {
  const std::string text = read_file(path);
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    // A syntax error, or a number too large for a double (1e400): drop the "[json.exception...] "
    // prefix of the message.
    std::string what = e.what();
    if (auto pos = what.find("] ");
        what.rfind("[json.exception", 0) == 0 && pos != std::string::npos)
      what = what.substr(pos + 2);
    throw InputError(path + ": not valid JSON (" + what + ")");
  }
}

}  // namespace cagebench
