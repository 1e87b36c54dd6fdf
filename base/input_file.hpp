#pragma once
// The one check every reader makes before opening an input file: it must be a regular file.

#include <cstdint>
#include <string>

namespace cagebench {

// The size in bytes of the regular file `path` (symbolic links followed). Throws InputError
// "NAME: no such file", or "NAME: not a regular file (a FIFO)" (a directory, a device, a
// socket), where NAME is `name` (default: the path). It only calls stat(), never open(), so
// that a FIFO or a device given as an input is refused at once instead of blocking the reader.
std::uintmax_t regular_file_size(const std::string& path, const std::string& name = "");

}  // namespace cagebench
