#include <smc/base/bytes.h>
#include <smc/base/error.h>

#include <bit>
#include <cstring>
#include <utility>

namespace smc {

// The layout is memcpy of the machine's representation; the header promises little-endian.
static_assert(std::endian::native == std::endian::little,
              "smc/base/bytes.h stores values in the machine's byte order, documented as "
              "little-endian: a big-endian port must swap bytes in put_*/get_*");
static_assert(sizeof(double) == 8 && sizeof(std::uint64_t) == 8);

namespace {

constexpr std::size_t kWord = 8;  // Bytes of a double or a size.

std::string at_offset(std::size_t offset) {
  return " at offset " + std::to_string(offset);
}

}  // namespace

void ByteWriter::put_double(double value) {
  char raw[kWord];
  std::memcpy(raw, &value, kWord);
  buffer_.append(raw, kWord);
}

void ByteWriter::put_size(std::uint64_t value) {
  char raw[kWord];
  std::memcpy(raw, &value, kWord);
  buffer_.append(raw, kWord);
}

void ByteWriter::put_bool(bool value) {
  buffer_.push_back(value ? '\1' : '\0');
}

void ByteWriter::put_string(std::string_view s) {
  put_size(s.size());
  buffer_.append(s.data(), s.size());
}

void ByteWriter::put_optional(const std::optional<double>& value) {
  put_bool(value.has_value());
  if (value) put_double(*value);
}

void ByteWriter::put_doubles(std::span<const double> values) {
  put_size(values.size());
  if (values.empty()) return;  // data() may be null.
  const std::size_t old = buffer_.size();
  buffer_.resize(old + values.size_bytes());
  std::memcpy(buffer_.data() + old, values.data(), values.size_bytes());
}

void ByteWriter::put_strings(const std::vector<std::string>& values) {
  put_size(values.size());
  for (const std::string& s : values) put_string(s);
}

std::string ByteWriter::take() noexcept {
  return std::exchange(buffer_, std::string());
}

const char* ByteReader::take(std::size_t n) {
  if (n > remaining()) {
    fail(std::to_string(n) + " bytes wanted" + at_offset(offset_) + ", " +
         std::to_string(remaining()) + " left");
  }
  const char* start = bytes_.data() + offset_;
  offset_ += n;
  return start;
}

double ByteReader::get_double() {
  double value;
  std::memcpy(&value, take(kWord), kWord);
  return value;
}

std::uint64_t ByteReader::get_size() {
  std::uint64_t value;
  std::memcpy(&value, take(kWord), kWord);
  return value;
}

bool ByteReader::get_bool() {
  const std::size_t at = offset_;
  const char byte = *take(1);
  if (byte != '\0' && byte != '\1') {
    fail("bool byte " + std::to_string(static_cast<unsigned char>(byte)) + at_offset(at) +
         " is neither 0 nor 1");
  }
  return byte == '\1';
}

std::uint64_t ByteReader::get_count(std::size_t min_item_bytes) {
  const std::size_t at = offset_;
  const std::uint64_t count = get_size();
  if (min_item_bytes == 0) min_item_bytes = 1;
  // count · min_item_bytes > remaining(), without overflow.
  if (count > remaining() / min_item_bytes) {
    fail("size " + std::to_string(count) + at_offset(at) + " announces at least " +
         std::to_string(min_item_bytes) + " bytes each, " + std::to_string(remaining()) + " left");
  }
  return count;
}

std::string ByteReader::get_string() {
  const std::size_t n = get_count(1);
  return std::string(take(n), n);
}

std::optional<double> ByteReader::get_optional() {
  if (!get_bool()) return std::nullopt;
  return get_double();
}

std::vector<double> ByteReader::get_doubles() {
  const std::size_t n = get_count(kWord);
  std::vector<double> values(n);
  if (n > 0) std::memcpy(values.data(), take(n * kWord), n * kWord);
  return values;
}

std::vector<std::string> ByteReader::get_strings() {
  const std::size_t n = get_count(kWord);  // Each string has at least its size.
  std::vector<std::string> values;
  values.reserve(n);
  for (std::size_t i = 0; i < n; ++i) values.push_back(get_string());
  return values;
}

void ByteReader::expect_done() const {
  if (!done()) fail(std::to_string(remaining()) + " bytes left over" + at_offset(offset_));
}

void ByteReader::fail(const std::string& what) {
  throw Error("corrupt message: " + what);
}

}  // namespace smc
