// sha256.h: SHA-256 of a byte stream (OpenSSL's EVP interface).
#pragma once

#include <cstddef>
#include <memory>
#include <string>

namespace gyrocal {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  void Update(const char* data, size_t size);
  std::string HexDigest();  // finishes the hash

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The hex SHA-256 of a whole file; Error naming it when it cannot be read.
std::string Sha256OfFile(const std::string& path);

}  // namespace gyrocal
