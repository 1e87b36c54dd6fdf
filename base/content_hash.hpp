#pragma once
// SHA-256 content hashes (OpenSSL), to name results by what they were computed from.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace cagebench {

// An incremental SHA-256 hash. add() appends bytes; hex() ends the hash and returns its 64
// lower-case hexadecimal digits (after which nothing more may be added).
class ContentHash {
 public:
  ContentHash();
  ~ContentHash();
  ContentHash(const ContentHash&) = delete;
  ContentHash& operator=(const ContentHash&) = delete;

  ContentHash& add(const void* data, std::size_t size);
  // A text, preceded by its length (so that "ab" + "c" and "a" + "bc" differ).
  ContentHash& add(std::string_view text);
  // A number's bytes as stored in memory (the doubles of a result bit for bit).
  template <class T>
  requires std::is_arithmetic_v<T> ContentHash& add_value(T value) {
    return add(&value, sizeof value);
  }
  // The elements' bytes, preceded by their count. T must be trivially copyable with no padding
  // (numbers, arrays of numbers, Eigen's fixed-size vectors of doubles).
  template <class T>
  ContentHash& add_vector(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    add_value(static_cast<std::uint64_t>(values.size()));
    return add(values.data(), values.size() * sizeof(T));
  }
  std::string hex();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The SHA-256 of `bytes`, 32 raw bytes.
std::array<unsigned char, 32> sha256(std::string_view bytes);

}  // namespace cagebench
