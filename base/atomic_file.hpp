#pragma once
// Files that appear complete or not at all, and the checks that keep writes where they belong.

#include <cstddef>
#include <string>
#include <vector>

namespace cagebench {

// Writes `content` to `path` through a temporary file in the same folder and a rename, so that
// readers never see a half-written file. Creates missing parent folders. A symbolic link is
// followed: its target is written (the temporary file lies in the target's folder) and the link
// stays a link. Throws InputError, before anything is written, when `path` exists and is not a
// regular file (a directory, a device, a FIFO, a socket) or is a link to a missing file, and
// when the folder cannot be written. The temporary file is `path` + ".tmp." + the process id.
void write_file_atomic(const std::string& path, const std::string& content);

// Writes all of `bytes` to the open descriptor `fd`, again after an interruption (EINTR). Returns
// false when a write fails.
bool write_all(int fd, const std::string& bytes);

// Reads a whole file. Throws InputError when it is not a regular file (regular_file_size) or
// cannot be opened.
std::string read_file(const std::string& path);

// True when `file_name` (no folder) is the name of a temporary file of write_file_atomic:
// "NAME.tmp.PID" with PID a decimal process id.
bool is_atomic_temporary_name(const std::string& file_name);

// Removes the temporary files write_file_atomic left directly in `folder` (not in its sub-folders)
// when its process was killed between the write and the rename: regular files with such a name
// whose process is this one or no longer runs. A missing folder has none. Returns how many were
// removed.
std::size_t remove_stale_temporary_files(const std::string& folder);

// The checks of an output file named by option OPTION, for a command to make before its work:
// throws InputError when `output` is one that write_file_atomic refuses (it exists and is not a
// regular file, or is a link to a missing file), and "OPTION: FILE is also an input (INPUT); not
// overwritten" when it names the same file as one of `inputs` (the same inode, through any link
// or spelling of the path). An empty `output` (none asked for) and empty inputs are skipped.
void require_safe_output(const std::string& option, const std::string& output,
                         const std::vector<std::string>& inputs);

// Throws InputError when `path`, made absolute and lexically normalised, does not lie strictly
// inside `folder` (likewise normalised): a path that climbs out with "..", or an absolute path
// elsewhere. Names only: links inside the folder are not resolved.
void require_inside_folder(const std::string& path, const std::string& folder);

}  // namespace cagebench
