#include "cagebench/mesh/packaged.hpp"

#include "cagebench/base/error.hpp"

#include <cstdlib>
#include <filesystem>

namespace cagebench {

std::string mesh_cache_dir() {
  if (const char* dir = std::getenv("CAGEBENCH_MESH_DIR"); dir && *dir) return dir;
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : "/tmp") + "/.cache/cagebench/meshes";
}

std::string packaged_mesh(const std::string& file_name) {
  const std::string path = mesh_cache_dir() + "/" + file_name;
  if (!std::filesystem::exists(path))
    throw InputError("packaged mesh " + file_name + " not found in " + mesh_cache_dir() +
                     " (run scripts/setup.sh, or set CAGEBENCH_MESH_DIR)");
  return path;
}

}  // namespace cagebench
