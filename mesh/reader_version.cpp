#include "cagebench/mesh/reader_version.hpp"

#include <assimp/version.h>

namespace cagebench {

std::string assimp_version() {
  return std::to_string(aiGetVersionMajor()) + "." + std::to_string(aiGetVersionMinor()) + "." +
         std::to_string(aiGetVersionPatch());
}

}  // namespace cagebench
