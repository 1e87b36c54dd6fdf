#include "cagebench/base/content_hash.hpp"

#include <openssl/evp.h>

#include <stdexcept>

namespace cagebench {

struct ContentHash::Impl {
  EVP_MD_CTX* context = nullptr;
};

ContentHash::ContentHash() : impl_(std::make_unique<Impl>()) {
  impl_->context = EVP_MD_CTX_new();
  if (!impl_->context || EVP_DigestInit_ex(impl_->context, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256: cannot initialise the digest");
}

ContentHash::~ContentHash() {
  EVP_MD_CTX_free(impl_->context);
}

ContentHash& ContentHash::add(const void* data, std::size_t size) {
  if (size > 0 && EVP_DigestUpdate(impl_->context, data, size) != 1)
    throw std::runtime_error("SHA-256: digest update failed");
  return *this;
}

ContentHash& ContentHash::add(std::string_view text) {
  add_value(static_cast<std::uint64_t>(text.size()));
  return add(text.data(), text.size());
}

std::string ContentHash::hex() {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_DigestFinal_ex(impl_->context, digest, &length) != 1)
    throw std::runtime_error("SHA-256: digest final failed");
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < length; ++i) {
    out += digits[digest[i] >> 4];
    out += digits[digest[i] & 15];
  }
  return out;
}

std::array<unsigned char, 32> sha256(std::string_view bytes) {
  std::array<unsigned char, 32> out{};
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), out.data(), &length, EVP_sha256(), nullptr) != 1 ||
      length != out.size())
    throw std::runtime_error("SHA-256: digest failed");
  return out;
}

}  // namespace cagebench
