#pragma once

#include <cstdint>
#include <string>

namespace pushlab {

// Hex SHA-256 of a file's bytes (OpenSSL EVP), and its size.
struct FileDigest {
  std::uintmax_t size = 0;
  std::string sha256;
};
FileDigest digest_file(const std::string& path);
std::string sha256_hex(const std::string& bytes);
// Hex MD5: only for ROS message-type sums, which are defined as MD5.
std::string md5_hex(const std::string& bytes);

}  // namespace pushlab
