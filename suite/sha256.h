// sha256.h — SHA-256 (FIPS 180-4), Tessera's own implementation, for the
// suite manifest's golden hashes (checkable with `sha256sum`).
// Streaming: update() any number of times, then hex() or digest() once.
// Does not: read files by itself beyond sha256File, or do HMAC.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace tessera::suite {

class Sha256 {
 public:
  Sha256();
  void update(std::span<const unsigned char> bytes);
  void update(std::string_view text);
  // The 32-byte digest; the object is finished afterwards (call reset()).
  std::array<std::uint8_t, 32> digest();
  // The digest as 64 lowercase hex digits.
  std::string hex();
  void reset();

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_;
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes hashed so far
};

// SHA-256 of `text`, as 64 lowercase hex digits.
std::string sha256Hex(std::string_view text);

// SHA-256 of a file's bytes; throws cli::FileError naming the file.
std::string sha256File(const std::filesystem::path& file);

}  // namespace tessera::suite
