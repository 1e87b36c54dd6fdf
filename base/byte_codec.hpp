#pragma once
// Binary encoding of results for the content store: numbers as their bytes in memory, so that a
// decoded double is bit for bit the encoded one.

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace cagebench {

// Thrown by ByteReader when the bytes end early or hold an impossible count.
struct MalformedBytes : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Appends values to a byte string.
class ByteWriter {
 public:
  template <class T>
  requires std::is_arithmetic_v<T>
  void value(T x) { bytes_.append(reinterpret_cast<const char*>(&x), sizeof x); }
  // The count, then the elements' bytes (T trivially copyable, as ContentHash::add_vector).
  template <class T>
  void vector(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    value(static_cast<std::uint64_t>(values.size()));
    bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads back what ByteWriter wrote, in the same order; throws MalformedBytes past the end.
class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  requires std::is_arithmetic_v<T> T value() {
    T x;
    take(&x, sizeof x);
    return x;
  }
  template <class T>
  std::vector<T> vector() {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto count = value<std::uint64_t>();
    if (count > (bytes_.size() - at_) / sizeof(T)) throw MalformedBytes("count past the end");
    std::vector<T> values(count);
    take(values.data(), count * sizeof(T));
    return values;
  }
  // Throws MalformedBytes unless every byte was read.
  void finish() const {
    if (at_ != bytes_.size()) throw MalformedBytes("bytes left over");
  }

 private:
  void take(void* out, std::size_t size) {
    if (size > bytes_.size() - at_) throw MalformedBytes("truncated");
    if (size > 0) std::memcpy(out, bytes_.data() + at_, size);
    at_ += size;
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
};

}  // namespace cagebench
