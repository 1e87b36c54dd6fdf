#include "cagebench/base/input_file.hpp"

#include "cagebench/base/error.hpp"

#include <sys/stat.h>

#include <cerrno>

namespace cagebench {
namespace {

// What a file of mode `mode` is, for messages.
std::string file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "an unknown kind of file";
}

}  // namespace

std::uintmax_t regular_file_size(const std::string& path, const std::string& name) {
  const std::string& label = name.empty() ? path : name;
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) throw InputError(label + ": no such file");
    throw InputError(label + ": cannot open file (cannot read its status)");
  }
  if (!S_ISREG(status.st_mode))
    throw InputError(label + ": not a regular file (" + file_kind(status.st_mode) + ")");
  return static_cast<std::uintmax_t>(status.st_size);
}

}  // namespace cagebench
