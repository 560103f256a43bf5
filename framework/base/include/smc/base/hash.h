#pragma once
/// @file hash.h
/// The one byte hash of smc: FNV-1a's prime with the offset basis smc has always used, 64 bits.
/// For fingerprints and file stamps (equal bytes, equal hash), not for security.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace smc {

/// Hashes bytes as they are added; the same bytes in the same order give the same value.
class ByteHash {
 public:
  void add(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) h_ = (h_ ^ bytes[i]) * 1099511628211ULL;
  }
  void add(std::string_view text) { add(text.data(), text.size()); }

  std::uint64_t value() const { return h_; }

  /// The value as 16 lower-case hex digits.
  std::string hex() const {
    static const char digits[] = "0123456789abcdef";
    std::string out(16, '0');
    for (int i = 0; i < 16; ++i)
      out[static_cast<std::size_t>(15 - i)] = digits[(h_ >> (4 * i)) & 15];
    return out;
  }

 private:
  std::uint64_t h_ = 1469598103934665603ULL;
};

}  // namespace smc
