#pragma once
/// @file bytes.h
/// A small binary codec, so that results can travel between processes (MPI ranks) bit-exactly:
/// doubles are copied bitwise, so NaN payloads, −0.0 and infinities survive.
///
/// Layout: every value is stored in the machine's own representation, copied with memcpy, which
/// is little-endian (checked at compile time): a double or a size is 8 bytes, a bool is one byte
/// 0 or 1, a string is its size then its bytes, a vector is its size then its items, an optional
/// is a bool then (when present) the value. There is no version tag and no padding: both ends
/// must be the same binary (the ranks of one MPI job), and the reader must read exactly the
/// sequence of calls the writer made.

#include <smc/base/export.h>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace smc {

/// Appends values to a growing byte string. Never throws except std::bad_alloc.
class SMC_API ByteWriter {
 public:
  void put_double(double value);        ///< 8 bytes, the bits of `value`.
  void put_size(std::uint64_t value);   ///< 8 bytes.
  void put_bool(bool value);            ///< 1 byte, 0 or 1.
  void put_string(std::string_view s);  ///< Its size, then its bytes (any bytes, NUL included).
  void put_optional(const std::optional<double>& value);     ///< A bool, then the value if any.
  void put_doubles(std::span<const double> values);          ///< Its size, then every value.
  void put_strings(const std::vector<std::string>& values);  ///< Its size, then every string.

  /// What has been written so far.
  const std::string& bytes() const noexcept { return buffer_; }
  /// Hands over what has been written; the writer is then empty, ready for a new message.
  std::string take() noexcept;

 private:
  std::string buffer_;
};

/// Reads the values a ByteWriter wrote, in the same order. It does not own the bytes: the
/// string viewed must outlive the reader.
///
/// Every get_* checks the bytes before it reads them, so that a truncated or corrupt message
/// never reads past the end (nor allocates for an absurd size): it throws smc::Error
/// "corrupt message: ..." naming the offset, and the reader's position is then unspecified.
class SMC_API ByteReader {
 public:
  /// Reads `bytes` from its start. The reader keeps a view: `bytes` must outlive it.
  explicit ByteReader(std::string_view bytes) noexcept : bytes_(bytes) {}

  /// @throws Error when fewer than 8 bytes are left.
  double get_double();
  /// @throws Error when fewer than 8 bytes are left.
  std::uint64_t get_size();
  /// @throws Error when no byte is left, or the byte is neither 0 nor 1.
  bool get_bool();
  /// @throws Error when the size or the bytes it announces are not all there.
  std::string get_string();
  /// @throws Error when the flag is bad, or the value it announces is not there.
  std::optional<double> get_optional();
  /// @throws Error when the size or the 8 × size bytes it announces are not all there.
  std::vector<double> get_doubles();
  /// @throws Error when the size, or any string it announces, is not all there.
  std::vector<std::string> get_strings();

  /// Reads the size of a sequence whose items take at least `min_item_bytes` (≥ 1) each, for a
  /// codec of a vector of structs: the size is then known not to exceed what is left.
  /// @throws Error when fewer than 8 bytes are left, or size · min_item_bytes > remaining().
  std::uint64_t get_count(std::size_t min_item_bytes);

  /// Bytes read so far: where the next value starts.
  std::size_t offset() const noexcept { return offset_; }
  /// Bytes not read yet.
  std::size_t remaining() const noexcept { return bytes_.size() - offset_; }
  /// Everything has been read.
  bool done() const noexcept { return offset_ == bytes_.size(); }
  /// @throws Error "corrupt message: N bytes left over at offset M" unless done().
  void expect_done() const;

  /// Throws smc::Error "corrupt message: <what>": for a codec that finds a value it cannot
  /// accept (an enumerator out of range, sizes that disagree).
  [[noreturn]] static void fail(const std::string& what);

 private:
  // Checks that `n` more bytes are there (else throws) and returns where they start.
  const char* take(std::size_t n);

  std::string_view bytes_;
  std::size_t offset_ = 0;
};

}  // namespace smc
