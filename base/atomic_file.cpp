#include "cagebench/base/atomic_file.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/base/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace cagebench {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTemporaryMarker = ".tmp.";

// What a file of type `type` is, for messages.
std::string file_kind(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory:
      return "a directory";
    case fs::file_type::fifo:
      return "a FIFO";
    case fs::file_type::character:
    case fs::file_type::block:
      return "a device";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

// The file a write to `path` changes: `path` itself, or the regular file a symbolic link leads
// to. Throws InputError for an existing non-regular file and for a link to nothing.
fs::path write_target(const std::string& path) {
  fs::path target(path);
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(target, ec))) {
    target = fs::canonical(target, ec);
    if (ec)
      throw InputError(path +
                       ": a symbolic link to a missing file (or a loop of links); not written");
  }
  const fs::file_status status = fs::status(target, ec);
  if (fs::exists(status) && !fs::is_regular_file(status))
    throw InputError(path + ": exists and is " + file_kind(status.type()) +
                     ", not a regular file; not replaced");
  return target;
}

// Creates `tmp` for writing, refusing to follow a link planted under its name; a file left
// under that name by an earlier process with the same id is removed first. Returns the
// descriptor, or -1.
int create_temporary(const fs::path& tmp, mode_t mode) {
  const int flags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;
  int fd = ::open(tmp.c_str(), flags, mode);
  if (fd < 0 && errno == EEXIST) {
    std::error_code ec;
    fs::remove(tmp, ec);  // removes a link itself, never its target
    fd = ::open(tmp.c_str(), flags, mode);
  }
  return fd;
}

// True when process `pid` runs (or exists but is not ours to signal).
bool process_runs(long long pid) {
  if (pid <= 0 || pid > INT_MAX) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

bool write_all(int fd, const std::string& content) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const fs::path target = write_target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  // A replaced file keeps its permissions; a new one gets the usual 0666 less the umask.
  struct stat old_stat {};
  const bool replacing = ::stat(target.c_str(), &old_stat) == 0;
  fs::path tmp = target;
  tmp += kTemporaryMarker + std::to_string(::getpid());
  const int fd = create_temporary(tmp, 0666);
  if (fd < 0) throw InputError(path + ": cannot write (folder missing or not writable)");
  if (replacing) (void)::fchmod(fd, old_stat.st_mode & 07777);
  const bool written = write_all(fd, content);
  const bool closed = ::close(fd) == 0;
  if (!written || !closed) {
    fs::remove(tmp, ec);
    throw InputError(path + ": write failed");
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path + ": cannot rename the temporary file into place");
  }
}

std::string read_file(const std::string& path) {
  regular_file_size(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool is_atomic_temporary_name(const std::string& file_name) {
  const std::string marker = kTemporaryMarker;
  const std::size_t at = file_name.rfind(marker);
  if (at == std::string::npos || at == 0) return false;
  const std::string pid = file_name.substr(at + marker.size());
  return !pid.empty() && pid.size() <= 10 &&
         pid.find_first_not_of("0123456789") == std::string::npos;
}

std::size_t remove_stale_temporary_files(const std::string& folder) {
  std::error_code ec;
  std::size_t removed = 0;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (!is_atomic_temporary_name(name) || !entry.is_regular_file(ec) || entry.is_symlink(ec))
      continue;
    const long long pid = std::stoll(
        name.substr(name.rfind(kTemporaryMarker) + std::string(kTemporaryMarker).size()));
    if (pid != ::getpid() && process_runs(pid)) continue;  // perhaps still being written
    if (fs::remove(entry.path(), ec)) ++removed;
  }
  return removed;
}

void require_safe_output(const std::string& option, const std::string& output,
                         const std::vector<std::string>& inputs) {
  if (output.empty()) return;
  try {
    write_target(output);
  } catch (const InputError& e) {
    throw InputError(option + ": " + e.what());
  }
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (!input.empty() && fs::equivalent(output, input, ec) && !ec)
      throw InputError(option + ": " + output + " is also an input (" + input +
                       "); not overwritten");
  }
}

void require_inside_folder(const std::string& path, const std::string& folder) {
  fs::path base = fs::absolute(folder).lexically_normal();
  if (base.filename().empty() && base.has_relative_path()) base = base.parent_path();
  const fs::path relative = fs::absolute(path).lexically_normal().lexically_relative(base);
  if (relative.empty() || relative == "." || *relative.begin() == "..")
    throw InputError(path + ": outside the output folder " + folder + "; not written");
}

}  // namespace cagebench
