// A small self-contained SHA-256 (FIPS 180-4), so the plugin can check its model files without
// OpenSSL. Used once per model load; speed is not a concern (a few MB at ~200 MB/s).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

namespace handflow::mp {

class Sha256 {
 public:
  Sha256();
  void update(std::span<const uint8_t> data);
  // The digest; the object must not be updated afterwards.
  std::array<uint8_t, 32> finish();

 private:
  void block(const uint8_t* p);
  std::array<uint32_t, 8> h_;
  std::array<uint8_t, 64> buf_{};
  size_t buf_len_ = 0;
  uint64_t total_bytes_ = 0;
};

// Lower-case hex SHA-256 of bytes.
std::string sha256_hex(std::span<const uint8_t> data);

}  // namespace handflow::mp
