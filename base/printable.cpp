#include "cagebench/base/printable.hpp"

namespace cagebench {

std::string printable_text(std::string_view text, std::size_t max_bytes) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  std::size_t i = 0;
  auto escape = [&](unsigned char c) {
    out.push_back('\\');
    out.push_back('x');
    out.push_back(kHex[c >> 4]);
    out.push_back(kHex[c & 15]);
  };
  while (i < text.size() && i < max_bytes) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      escape(c);
      ++i;
      continue;
    }
    if (c < 0x80) {
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    // A UTF-8 sequence: a lead byte and 1 to 3 continuation bytes (no overlong lead 0xc0/0xc1).
    const std::size_t length = c >= 0xf0 && c <= 0xf4 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 ? 2 : 0;
    bool valid = length > 0 && c < 0xf5 && i + length <= text.size();
    for (std::size_t k = 1; valid && k < length; ++k)
      valid = (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
    if (!valid) {
      escape(c);
      ++i;
      continue;
    }
    for (std::size_t k = 0; k < length; ++k) out.push_back(text[i + k]);
    i += length;
  }
  if (i < text.size()) out.append(3, '.');
  return out;
}

}  // namespace cagebench
