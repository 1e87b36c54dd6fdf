#pragma once
// A folder of results named by a content hash of what they were computed from, shared by every
// command and by later runs. Entries appear whole or not at all; any entry that is not exactly
// what was written is a miss. Through the default store, tetrahedralize (mesh/tet_mesh.hpp),
// skeletonize (features/skeleton.hpp) and find_necks' distance field and tet widths return the
// stored value, bit for bit the computed one, when there is one, and save it otherwise.

#include "cagebench/base/byte_codec.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace cagebench {

// The version of the entries' layout; entries of another version are misses. Each cached
// computation also puts its own version into its key (bumped when its results change).
constexpr std::uint32_t kContentStoreFormat = 1;

// The largest size of the folder when CAGEBENCH_CACHE_MAX_MB does not say.
constexpr double kDefaultContentStoreMegabytes = 2048;

class ContentStore {
 public:
  // A store in `folder` (created when first written) holding at most `max_bytes`.
  ContentStore(std::string folder, std::uint64_t max_bytes);

  // The payload stored under (kind, key) when its entry is whole: its header names this format,
  // `kind` and `key`, and the payload's size and SHA-256 are the recorded ones. nullopt otherwise
  // (missing, truncated, corrupted, another format). A hit makes the entry the newest for
  // eviction. Never throws for file-system errors.
  std::optional<std::string> load(std::string_view kind, const std::string& key) const;

  // Stores `payload` under (kind, key): written to a temporary file of a name no other writer
  // uses, then renamed over the entry, so that readers and concurrent writers of the same key
  // see one whole entry. Then removes the oldest entries (by time of last write or hit) while
  // the folder's entries add up to more than max_bytes, and temporary files left for more than
  // an hour by killed writers. Returns false, writing nothing, when the folder cannot be
  // written; never throws for file-system errors (the store only saves time).
  bool save(std::string_view kind, const std::string& key, const std::string& payload) const;

  // The entry's file: FOLDER/KIND-KEY.entry.
  std::string entry_path(std::string_view kind, const std::string& key) const;

  const std::string& folder() const { return folder_; }
  std::uint64_t max_bytes() const { return max_bytes_; }

 private:
  void evict() const;
  std::string folder_;
  std::uint64_t max_bytes_;
};

// The store that the library's cached computations use; null (the default in every process
// until set) computes everything. The program sets it from the environment and --no-cache.
void set_default_content_store(std::shared_ptr<const ContentStore> store);
std::shared_ptr<const ContentStore> default_content_store();

// The store the environment asks for: none when CAGEBENCH_NO_CACHE is 1; otherwise the folder
// $CAGEBENCH_CACHE_DIR, else $XDG_CACHE_HOME/cagebench/features, else
// $HOME/.cache/cagebench/features (none when neither is set), of at most CAGEBENCH_CACHE_MAX_MB
// megabytes (default kDefaultContentStoreMegabytes). Throws InputError naming the variable when
// CAGEBENCH_NO_CACHE is not empty, 0 or 1, or CAGEBENCH_CACHE_MAX_MB is not a number in
// (0, 1e9].
std::shared_ptr<const ContentStore> content_store_from_environment();

// The value computed by `compute`, through the default store: the entry (kind, key) decoded by
// `decode` (ByteReader& -> T) when it is there and decodes completely, otherwise compute()'s
// value, encoded by `encode` (const T&, ByteWriter&) and saved. The key must name every input of
// compute() and the version of its code.
template <class T, class Compute, class Encode, class Decode>
T cached(std::string_view kind, const std::string& key, Compute&& compute, Encode&& encode,
         Decode&& decode) {
  const std::shared_ptr<const ContentStore> store = default_content_store();
  if (!store) return compute();
  if (const std::optional<std::string> bytes = store->load(kind, key)) {
    try {
      ByteReader reader(*bytes);
      T value = decode(reader);
      reader.finish();
      return value;
    } catch (const MalformedBytes&) {
      // A whole entry that does not decode (written by other code): recomputed and replaced.
    }
  }
  T value = compute();
  ByteWriter writer;
  encode(value, writer);
  store->save(kind, key, writer.bytes());
  return value;
}

}  // namespace cagebench
