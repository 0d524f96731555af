#pragma once
// SHA-256 through OpenSSL's EVP interface, incremental so large datasets hash while they stream.
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace lwir {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void update(const void* data, std::size_t size);
  void update(std::string_view text) { update(text.data(), text.size()); }
  // Lower-case hex digest; the object cannot be updated afterwards.
  std::string hex_digest();

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

std::string sha256_hex(std::string_view text);
std::string sha256_file_hex(const std::string& path);

}  // namespace lwir
