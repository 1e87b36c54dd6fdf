#include "cagebench/bench/versions.hpp"

#include "cagebench/mesh/reader_version.hpp"

#include <CGAL/version.h>
#include <oneapi/tbb/version.h>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace cagebench {

std::map<std::string, std::string> core_library_versions() {
  const auto n = [](auto x) { return std::to_string(x); };
  return {
      {"cagebench", CAGEBENCH_VERSION},
      {"CGAL", CGAL_VERSION_STR},
      {"Eigen",
       n(EIGEN_WORLD_VERSION) + "." + n(EIGEN_MAJOR_VERSION) + "." + n(EIGEN_MINOR_VERSION)},
      {"assimp", assimp_version()},
      {"TBB", TBB_VERSION_STRING},
      {"nlohmann_json", n(NLOHMANN_JSON_VERSION_MAJOR) + "." + n(NLOHMANN_JSON_VERSION_MINOR) +
                            "." + n(NLOHMANN_JSON_VERSION_PATCH)},
  };
}

}  // namespace cagebench
