#pragma once
// Files that appear complete or not at all.

#include <string>

namespace cagebench {

// Writes `content` to `path` through a temporary file in the same folder and a rename, so that
// readers never see a half-written file. Creates missing parent folders. Throws InputError when
// the folder cannot be written.
void write_file_atomic(const std::string& path, const std::string& content);

// Reads a whole file. Throws InputError when it cannot be opened.
std::string read_file(const std::string& path);

}  // namespace cagebench
