#include "pushlab/io/sha256.h"

#include <openssl/evp.h>

#include <fstream>
#include <memory>
#include <vector>

#include "pushlab/io/input_error.h"

namespace pushlab {
namespace {

class Hasher {
 public:
  explicit Hasher(const EVP_MD* md = EVP_sha256())
      : ctx_(EVP_MD_CTX_new(), &EVP_MD_CTX_free) {
    EVP_DigestInit_ex(ctx_.get(), md, nullptr);
  }
  void update(const void* data, size_t n) {
    EVP_DigestUpdate(ctx_.get(), data, n);
  }
  std::string hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int n = 0;
    EVP_DigestFinal_ex(ctx_.get(), md, &n);
    static const char* digits = "0123456789abcdef";
    std::string out;
    for (unsigned i = 0; i < n; ++i) {
      out += digits[md[i] >> 4];
      out += digits[md[i] & 15];
    }
    return out;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx_;
};

}  // namespace

FileDigest digest_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_in_file(path, "cannot open file");
  Hasher hasher;
  FileDigest digest;
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto n = in.gcount();
    if (n > 0) {
      hasher.update(buffer.data(), static_cast<size_t>(n));
      digest.size += static_cast<std::uintmax_t>(n);
    }
  }
  digest.sha256 = hasher.hex();
  return digest;
}

std::string sha256_hex(const std::string& bytes) {
  Hasher hasher;
  hasher.update(bytes.data(), bytes.size());
  return hasher.hex();
}

std::string md5_hex(const std::string& bytes) {
  Hasher hasher(EVP_md5());
  hasher.update(bytes.data(), bytes.size());
  return hasher.hex();
}

}  // namespace pushlab
