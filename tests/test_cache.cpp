// The content store of tet meshes, distance fields and skeletons: entries are exact or misses,
// concurrent writers leave one whole entry, the size bound evicts the oldest, and a command gives
// byte for byte the same results cold, warm, after corruption and without the cache.

#include "cagebench/base/content_store.hpp"
#include "cli_runner.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

namespace cagebench {
namespace {

namespace fs = std::filesystem;
using testing::fresh_temp_dir;
using testing::run_cagebench;
using testing::shell_quote;

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::string payload(std::size_t size, char seed) {
  std::string s(size, '\0');
  for (std::size_t i = 0; i < size; ++i) s[i] = static_cast<char>(seed + 31 * i);
  return s;
}

const std::string kKey(64, 'a');

TEST(ContentStore, ReturnsWhatWasSavedAndMissesOtherKeysAndKinds) {
  const ContentStore store(fresh_temp_dir("store_roundtrip"), 1 << 30);
  EXPECT_FALSE(store.load("tetmesh", kKey));
  const std::string bytes = payload(10000, 3);
  ASSERT_TRUE(store.save("tetmesh", kKey, bytes));
  EXPECT_EQ(store.load("tetmesh", kKey), bytes);
  EXPECT_FALSE(store.load("skeleton", kKey));
  EXPECT_FALSE(store.load("tetmesh", std::string(64, 'b')));
  ASSERT_TRUE(store.save("tetmesh", kKey, "other"));
  EXPECT_EQ(store.load("tetmesh", kKey), "other");
}

TEST(ContentStore, CorruptedOrTruncatedEntriesAreMisses) {
  const ContentStore store(fresh_temp_dir("store_corrupt"), 1 << 30);
  const std::string bytes = payload(5000, 7);
  ASSERT_TRUE(store.save("distance", kKey, bytes));
  const std::string path = store.entry_path("distance", kKey);
  const std::string whole = read_bytes(path);
  for (std::size_t at :
       {std::size_t{0}, std::size_t{20}, std::size_t{40}, whole.size() / 2, whole.size() - 1}) {
    std::string flipped = whole;
    flipped[at] ^= 0x10;
    write_bytes(path, flipped);
    EXPECT_FALSE(store.load("distance", kKey)) << "byte " << at << " changed";
  }
  for (std::size_t size :
       {std::size_t{0}, std::size_t{10}, whole.size() - 5000, whole.size() - 1}) {
    write_bytes(path, whole.substr(0, size));
    EXPECT_FALSE(store.load("distance", kKey)) << "cut to " << size << " bytes";
  }
  write_bytes(path, whole + "x");
  EXPECT_FALSE(store.load("distance", kKey)) << "a byte appended";
  write_bytes(path, whole);
  EXPECT_EQ(store.load("distance", kKey), bytes);
}

TEST(ContentStore, TheSizeBoundEvictsTheOldestEntries) {
  const std::string dir = fresh_temp_dir("store_evict");
  const ContentStore store(dir, 350000);
  std::vector<std::string> keys;
  for (int i = 0; i < 6; ++i) {
    std::string key(64, 'c');
    key.back() = static_cast<char>('0' + i);
    keys.push_back(key);
    ASSERT_TRUE(store.save("skeleton", keys.back(), payload(100000, static_cast<char>(i))));
    // Entry times at least 10 ms apart, so that their order is their age.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (i == 1) {
      ASSERT_TRUE(store.load("skeleton", keys[0]));  // a hit makes the first one the newest
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  std::uintmax_t total = 0;
  for (const auto& entry : fs::directory_iterator(dir)) total += entry.file_size();
  EXPECT_LE(total, 350000u);
  // Three of 100 kB fit: the last two written and the first, hit after the second was written,
  // stayed until the newer ones pushed it out.
  EXPECT_TRUE(store.load("skeleton", keys[5]));
  EXPECT_TRUE(store.load("skeleton", keys[4]));
  EXPECT_TRUE(store.load("skeleton", keys[3]));
  EXPECT_FALSE(store.load("skeleton", keys[2]));
  EXPECT_FALSE(store.load("skeleton", keys[1]));
  EXPECT_FALSE(store.load("skeleton", keys[0]));
}

TEST(ContentStore, ConcurrentWritersOfOneKeyLeaveOneWholeEntry) {
  const std::string dir = fresh_temp_dir("store_concurrent");
  const std::string a = payload(2000000, 1), b = payload(2000000, 2);
  std::vector<pid_t> children;
  for (int p = 0; p < 2; ++p) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const ContentStore store(dir, 1 << 30);
      bool ok = true;
      for (int i = 0; i < 20; ++i) ok = store.save("tetmesh", kKey, p == 0 ? a : b) && ok;
      ::_exit(ok ? 0 : 1);
    }
    children.push_back(pid);
  }
  // Read while they write: every read is a miss or one of the two payloads whole.
  const ContentStore store(dir, 1 << 30);
  int hits = 0;
  for (int i = 0; i < 200; ++i)
    if (const std::optional<std::string> got = store.load("tetmesh", kKey)) {
      ++hits;
      EXPECT_TRUE(*got == a || *got == b);
    }
  for (pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  const std::optional<std::string> last = store.load("tetmesh", kKey);
  ASSERT_TRUE(last);
  EXPECT_TRUE(*last == a || *last == b);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u) << "no temporary file is left";
  (void)hits;
}

// The JSON a command printed, without its timings (which differ from run to run).
nlohmann::json without_timings(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto& [key, value] : j.items())
      if (key != "timing_ms" && !(key.size() > 3 && key.substr(key.size() - 3) == "_ms"))
        out[key] = without_timings(value);
    return out;
  }
  if (j.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (auto& value : j) out.push_back(without_timings(value));
    return out;
  }
  return j;
}

// The entries of the cache folder: file name -> bytes.
std::map<std::string, std::string> entries(const std::string& dir) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    out[entry.path().filename().string()] = read_bytes(entry.path().string());
  return out;
}

std::string entry_of_kind(const std::map<std::string, std::string>& files,
                          const std::string& kind) {
  for (const auto& [name, bytes] : files)
    if (name.rfind(kind + "-", 0) == 0) return name;
  return {};
}

// A command run with the cache folder `cache` (none: --no-cache), its output without timings.
class CacheCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    object_dir_ = new std::string(fresh_temp_dir("cache_object"));
    object_ = *object_dir_ + "/dumbbell.off";
    const testing::CliResult made = run_cagebench("object dumbbell --out " + shell_quote(object_));
    ASSERT_EQ(made.exit_code, 0) << made.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*object_dir_);
    delete object_dir_;
  }

  // Runs `cagebench COMMAND OBJECT ARGS --json` with CAGEBENCH_CACHE_DIR=cache.
  std::string run(const std::string& cache, const std::string& command,
                  const std::string& args = "") {
    ::setenv("CAGEBENCH_CACHE_DIR", cache.c_str(), 1);
    ::unsetenv("CAGEBENCH_NO_CACHE");
    ::unsetenv("CAGEBENCH_CACHE_MAX_MB");
    const testing::CliResult r =
        run_cagebench(command + " " + shell_quote(object_) + " " + args + " --json", 300);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return without_timings(nlohmann::json::parse(r.out)).dump(1);
  }

  static std::string* object_dir_;
  static std::string object_;
};
std::string* CacheCli::object_dir_ = nullptr;
std::string CacheCli::object_;

TEST_F(CacheCli, WarmNecksAndLoopsAreByteIdenticalToColdAndToNoCache) {
  const std::string cache = fresh_temp_dir("cache_warm");
  const std::string cold_loops = run(cache, "loops", "--features both");
  const std::map<std::string, std::string> after_cold = entries(cache);
  for (const char* kind : {"meshreport", "tetmesh", "distance", "tetwidths", "skeleton"})
    EXPECT_FALSE(entry_of_kind(after_cold, kind).empty()) << "no " << kind << " entry";
  EXPECT_EQ(after_cold.size(), 5u);
  const std::string warm_loops = run(cache, "loops", "--features both");
  EXPECT_EQ(warm_loops, cold_loops);
  EXPECT_EQ(entries(cache), after_cold) << "a warm run rewrites nothing";
  const std::string warm_necks = run(cache, "necks");
  EXPECT_EQ(entries(cache), after_cold) << "necks shares the loops' entries";
  EXPECT_EQ(warm_necks, run(cache, "necks", "--no-cache"));
  EXPECT_EQ(warm_loops, run(cache, "loops", "--features both --no-cache"));
  EXPECT_EQ(entries(cache), after_cold) << "--no-cache writes nothing";
  // The mesh checks' report, read back from the loops' entry, is the one computed afresh.
  EXPECT_EQ(run(cache, "info"), run(cache, "info", "--no-cache"));
  EXPECT_EQ(entries(cache), after_cold) << "info shares the loops' mesh report";

  const std::string other = fresh_temp_dir("cache_necks_cold");
  EXPECT_EQ(run(other, "necks"), warm_necks) << "necks cold";
  EXPECT_EQ(run(other, "necks"), warm_necks) << "necks warm";
}

TEST_F(CacheCli, CorruptedOrTruncatedEntriesAreRebuiltTheSame) {
  const std::string cache = fresh_temp_dir("cache_corrupt");
  const std::string cold = run(cache, "loops", "--features both");
  const std::map<std::string, std::string> whole = entries(cache);
  ASSERT_EQ(whole.size(), 5u);
  int n = 0;
  for (const auto& [name, bytes] : whole) {
    const std::string path = cache + "/" + name;
    if (n++ % 2 == 0) {
      std::string flipped = bytes;
      flipped[bytes.size() / 2] ^= 0x01;
      write_bytes(path, flipped);
    } else {
      write_bytes(path, bytes.substr(0, bytes.size() / 3));
    }
  }
  EXPECT_EQ(run(cache, "loops", "--features both"), cold);
  EXPECT_EQ(entries(cache), whole) << "every damaged entry rewritten as it was";
}

TEST_F(CacheCli, AChangedParameterMisses) {
  const std::string cache = fresh_temp_dir("cache_parameter");
  const nlohmann::json first = nlohmann::json::parse(run(cache, "necks"));
  const std::map<std::string, std::string> before = entries(cache);
  ASSERT_EQ(before.size(), 4u);  // mesh report, tet mesh, distance field, tet widths
  const double cell = first.at("cell_size").get<double>();
  const nlohmann::json finer =
      nlohmann::json::parse(run(cache, "necks", "--cell-size " + std::to_string(0.8 * cell)));
  EXPECT_NE(finer.at("tet_vertices"), first.at("tet_vertices"));
  const std::map<std::string, std::string> after = entries(cache);
  EXPECT_EQ(after.size(), 7u) << "three new entries beside the old ones (the same mesh report)";
  for (const auto& [name, bytes] : before) EXPECT_EQ(after.at(name), bytes);
  EXPECT_EQ(nlohmann::json::parse(run(cache, "necks")), first);
}

TEST_F(CacheCli, TheSizeBoundHoldsAfterARun) {
  const std::string cache = fresh_temp_dir("cache_bound");
  ::setenv("CAGEBENCH_CACHE_DIR", cache.c_str(), 1);
  ::setenv("CAGEBENCH_CACHE_MAX_MB", "0.5", 1);
  const testing::CliResult r =
      run_cagebench("loops " + shell_quote(object_) + " --features both --json", 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::uintmax_t total = 0;
  for (const auto& entry : fs::directory_iterator(cache)) total += entry.file_size();
  EXPECT_LE(total, 512u * 1024u);
  ::unsetenv("CAGEBENCH_CACHE_MAX_MB");
}

TEST_F(CacheCli, BadCacheVariablesAreRefusedInOneLine) {
  ::setenv("CAGEBENCH_CACHE_DIR", fresh_temp_dir("cache_bad").c_str(), 1);
  for (const auto& [name, value] :
       std::vector<std::pair<std::string, std::string>>{{"CAGEBENCH_CACHE_MAX_MB", "-1"},
                                                        {"CAGEBENCH_CACHE_MAX_MB", "lots"},
                                                        {"CAGEBENCH_NO_CACHE", "yes"}}) {
    ::setenv(name.c_str(), value.c_str(), 1);
    const testing::CliResult r = run_cagebench("necks " + shell_quote(object_) + " --json");
    EXPECT_EQ(r.exit_code, 2) << name << "=" << value;
    EXPECT_TRUE(r.out.empty());
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    ::unsetenv(name.c_str());
  }
}

}  // namespace
}  // namespace cagebench
