#include "cagebench/base/content_store.hpp"

#include "cagebench/base/atomic_file.hpp"

#include "cagebench/base/content_hash.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/base/number_range.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <vector>

namespace cagebench {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[16] = {'c', 'a', 'g', 'e', 'b', 'e', 'n', 'c',
                             'h', ' ', 'c', 'a', 'c', 'h', 'e', '\n'};
constexpr const char* kEntrySuffix = ".entry";
constexpr const char* kTemporaryMarker = ".entry.tmp.";

// The header of an entry: magic, format, kind, key, payload size; then the payload's SHA-256.
std::string header(std::string_view kind, const std::string& key, const std::string& payload) {
  ByteWriter w;
  w.value(kContentStoreFormat);
  w.value(static_cast<std::uint32_t>(kind.size()));
  w.value(static_cast<std::uint32_t>(key.size()));
  w.value(static_cast<std::uint64_t>(payload.size()));
  std::string out(kMagic, sizeof kMagic);
  out += w.bytes();
  out += kind;
  out += key;
  const std::array<unsigned char, 32> digest = sha256(payload);
  out.append(reinterpret_cast<const char*>(digest.data()), digest.size());
  return out;
}

std::mutex default_mutex;
std::shared_ptr<const ContentStore> default_store;

}  // namespace

ContentStore::ContentStore(std::string folder, std::uint64_t max_bytes)
    : folder_(std::move(folder)), max_bytes_(max_bytes) {}

std::string ContentStore::entry_path(std::string_view kind, const std::string& key) const {
  return (fs::path(folder_) / (std::string(kind) + "-" + key + kEntrySuffix)).string();
}

std::optional<std::string> ContentStore::load(std::string_view kind, const std::string& key) const {
  const std::string path = entry_path(kind, key);
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return std::nullopt;
  // The expected header for this kind and key, but for the size and digest it records.
  const std::size_t fixed = sizeof kMagic + 4 + 4 + 4 + 8;
  const std::size_t head = fixed + kind.size() + key.size() + 32;
  if (bytes.size() < head || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    return std::nullopt;
  try {
    const std::string numbers = bytes.substr(sizeof kMagic, fixed - sizeof kMagic);
    ByteReader r(numbers);
    if (r.value<std::uint32_t>() != kContentStoreFormat) return std::nullopt;
    if (r.value<std::uint32_t>() != kind.size()) return std::nullopt;
    if (r.value<std::uint32_t>() != key.size()) return std::nullopt;
    const auto size = r.value<std::uint64_t>();
    if (bytes.compare(fixed, kind.size(), kind) != 0 ||
        bytes.compare(fixed + kind.size(), key.size(), key) != 0 || size != bytes.size() - head)
      return std::nullopt;
  } catch (const MalformedBytes&) {
    return std::nullopt;
  }
  std::string payload = bytes.substr(head);
  const std::array<unsigned char, 32> digest = sha256(payload);
  if (std::memcmp(digest.data(), bytes.data() + head - 32, 32) != 0) return std::nullopt;
  std::error_code ec;
  fs::last_write_time(path, fs::file_time_type::clock::now(), ec);  // newest for eviction
  return payload;
}

bool ContentStore::save(std::string_view kind, const std::string& key,
                        const std::string& payload) const {
  std::error_code ec;
  fs::create_directories(folder_, ec);
  const std::string path = entry_path(kind, key);
  std::string tmp =
      path.substr(0, path.size() - std::strlen(kEntrySuffix)) + kTemporaryMarker + "XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) return false;
  const bool written = write_all(fd, header(kind, key, payload)) && write_all(fd, payload);
  const bool closed = ::close(fd) == 0;
  if (!written || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    return false;
  }
  evict();
  return true;
}

void ContentStore::evict() const {
  struct File {
    fs::path path;
    fs::file_time_type time;
    std::uintmax_t size;
  };
  std::vector<File> entries;
  std::uintmax_t total = 0;
  std::error_code ec;
  const auto now = fs::file_time_type::clock::now();
  for (const auto& entry : fs::directory_iterator(folder_, ec)) {
    std::error_code e;
    if (!entry.is_regular_file(e) || entry.is_symlink(e)) continue;
    const std::string name = entry.path().filename().string();
    const fs::file_time_type time = entry.last_write_time(e);
    if (e) continue;
    if (name.find(kTemporaryMarker) != std::string::npos) {
      if (now - time > std::chrono::hours(1)) fs::remove(entry.path(), e);
      continue;
    }
    if (name.size() <= std::strlen(kEntrySuffix) ||
        name.compare(name.size() - std::strlen(kEntrySuffix), std::string::npos, kEntrySuffix) != 0)
      continue;
    const std::uintmax_t size = entry.file_size(e);
    if (e) continue;
    entries.push_back({entry.path(), time, size});
    total += size;
  }
  if (total <= max_bytes_) return;
  std::sort(entries.begin(), entries.end(), [](const File& a, const File& b) {
    return a.time != b.time ? a.time < b.time : a.path < b.path;
  });
  for (const File& f : entries) {
    if (total <= max_bytes_) break;
    std::error_code e;
    fs::remove(f.path, e);  // another process may have removed it: counted as gone all the same
    total -= f.size;
  }
}

void set_default_content_store(std::shared_ptr<const ContentStore> store) {
  const std::lock_guard<std::mutex> lock(default_mutex);
  default_store = std::move(store);
}

std::shared_ptr<const ContentStore> default_content_store() {
  const std::lock_guard<std::mutex> lock(default_mutex);
  return default_store;
}

std::shared_ptr<const ContentStore> content_store_from_environment() {
  const char* no_cache = std::getenv("CAGEBENCH_NO_CACHE");
  if (no_cache && *no_cache) {
    const std::string value = no_cache;
    if (value == "1") return nullptr;
    if (value != "0") throw InputError("CAGEBENCH_NO_CACHE: expected 0 or 1, got " + value);
  }
  double megabytes = kDefaultContentStoreMegabytes;
  if (const char* max = std::getenv("CAGEBENCH_CACHE_MAX_MB"); max && *max) {
    const NumberRange range = above_up_to(0, 1e9);
    const std::optional<double> x = parse_real(max);
    if (!x || !range.contains(*x))
      throw InputError("CAGEBENCH_CACHE_MAX_MB: " + range.refusal(max));
    megabytes = *x;
  }
  std::string folder;
  if (const char* dir = std::getenv("CAGEBENCH_CACHE_DIR"); dir && *dir) {
    folder = dir;
  } else if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) {
    folder = (fs::path(xdg) / "cagebench" / "features").string();
  } else if (const char* home = std::getenv("HOME"); home && *home) {
    folder = (fs::path(home) / ".cache" / "cagebench" / "features").string();
  } else {
    return nullptr;
  }
  return std::make_shared<const ContentStore>(
      folder, static_cast<std::uint64_t>(megabytes * 1024.0 * 1024.0));
}

}  // namespace cagebench
