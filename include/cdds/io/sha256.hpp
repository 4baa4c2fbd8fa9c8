// SHA-256 (FIPS 180-4, unchanged from 180-2): the checksum of actor files and checkpoints
// (docs/formats.md, "Checksums"). Streaming: update() any number of times, then digest().
// Tested against the FIPS 180-2 example vectors (tests/io/sha256_test.cpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace cdds::io {

class Sha256 {
 public:
  // portable: the portable compression even where the CPU has SHA extensions (for tests).
  explicit Sha256(bool portable = false);
  // Appends `n` bytes to the message.
  void update(const void* data, size_t n);
  void update(const std::string& s) { update(s.data(), s.size()); }
  // Pads, finishes and returns the 32-byte digest; the object is then reset to an empty message.
  std::array<uint8_t, 32> digest();
  // digest() as 64 lower-case hex digits.
  std::string hex_digest();

 private:
  void compress(const uint8_t* block);  // one 64-byte block into state_
  bool portable_;
  std::array<uint32_t, 8> state_;
  std::array<uint8_t, 64> buffer_;  // a partial block
  size_t buffered_ = 0;             // bytes in buffer_
  uint64_t length_ = 0;             // message length so far (bytes)
};

// The SHA-256 of `n` bytes as 64 lower-case hex digits.
std::string sha256_hex(const void* data, size_t n);
// The same with the portable compression, whatever the CPU has (for tests).
std::string sha256_hex_portable(const void* data, size_t n);
// The compression this CPU runs: "sha-ni" (x86 SHA extensions) or "portable".
const char* sha256_implementation();
inline std::string sha256_hex(const std::string& s) { return sha256_hex(s.data(), s.size()); }

}  // namespace cdds::io
