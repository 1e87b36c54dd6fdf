#pragma once
// The version of the library behind read_mesh's formats, for result files.

#include <string>

namespace cagebench {

// "MAJOR.MINOR.PATCH" of the assimp library loaded at run time.
std::string assimp_version();

}  // namespace cagebench
