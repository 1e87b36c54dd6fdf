#pragma once
// Versions of cagebench and the libraries it is built with, for result files.

#include <map>
#include <string>

namespace cagebench {

// {"cagebench", "CGAL", "Eigen", "assimp", "TBB", "nlohmann_json"} -> version string.
std::map<std::string, std::string> core_library_versions();

}  // namespace cagebench
