#pragma once
// Where the packaged meshes live.

#include <string>

namespace cagebench {

// The folder holding the unpacked libcgal-demo meshes: $CAGEBENCH_MESH_DIR when set, else
// $HOME/.cache/cagebench/meshes (scripts/setup.sh unpacks them there).
std::string mesh_cache_dir();

// The path of a packaged mesh by file name ("bear.off"). Throws InputError naming the folder and
// the set-up script when the file is not there.
std::string packaged_mesh(const std::string& file_name);

}  // namespace cagebench
