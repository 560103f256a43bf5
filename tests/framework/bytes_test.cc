// The byte codec: bit-exact round trips of every kind of value (NaN payloads, −0.0, infinities,
// denormals, NUL bytes), the documented layout, and a named smc::Error for every truncated or
// corrupt message (never a read past the end: the prefixes below are exact-size allocations,
// so that AddressSanitizer sees any over-read).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/bytes.h>
#include <smc/base/error.h>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "support/expect.h"

namespace smc {
namespace {
namespace bytes_test {

using test::message_of;
using ::testing::StartsWith;

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

// Doubles that a value-based copy could lose: NaNs with payloads and signs, a signalling NaN,
// both zeros, both infinities, denormals and the extremes.
std::vector<double> awkward_doubles() {
  using L = std::numeric_limits<double>;
  return {std::bit_cast<double>(std::uint64_t{0x7ff80000deadbeef}),  // Quiet NaN, payload.
          std::bit_cast<double>(std::uint64_t{0xfff8000000000123}),  // Negative quiet NaN.
          std::bit_cast<double>(std::uint64_t{0x7ff0000000000001}),  // Signalling NaN.
          -0.0,
          0.0,
          L::infinity(),
          -L::infinity(),
          L::denorm_min(),
          -L::denorm_min(),
          std::bit_cast<double>(std::uint64_t{0x000fffffffffffff}),  // Largest denormal.
          L::max(),
          L::lowest(),
          1.0 / 3.0};
}

// An exact-size heap copy of the first `n` bytes, so that reading byte n is an ASan error.
std::unique_ptr<char[]> prefix(const std::string& bytes, std::size_t n) {
  auto copy = std::make_unique<char[]>(n == 0 ? 1 : n);
  std::memcpy(copy.get(), bytes.data(), n);
  return copy;
}

TEST(Bytes, DoublesRoundTripBitExactSingleVectorAndOptional) {
  const std::vector<double> values = awkward_doubles();
  ByteWriter out;
  for (double v : values) out.put_double(v);
  out.put_doubles(values);
  for (double v : values) out.put_optional(v);
  EXPECT_EQ(out.bytes().size(), 8 * values.size() + (8 + 8 * values.size()) + 9 * values.size());

  ByteReader in(out.bytes());
  for (double v : values) EXPECT_EQ(bits(in.get_double()), bits(v));
  const std::vector<double> read = in.get_doubles();
  ASSERT_EQ(read.size(), values.size());
  EXPECT_EQ(std::memcmp(read.data(), values.data(), values.size() * sizeof(double)), 0);
  for (double v : values) {
    const std::optional<double> o = in.get_optional();
    ASSERT_TRUE(o.has_value());
    EXPECT_EQ(bits(*o), bits(v));
  }
  EXPECT_TRUE(in.done());
  EXPECT_NO_THROW(in.expect_done());
}

TEST(Bytes, LayoutIsLittleEndianWordsOneByteBoolsAndSizePrefixes) {
  ByteWriter out;
  out.put_size(0x0102030405060708);
  out.put_double(std::bit_cast<double>(std::uint64_t{0x7ff80000deadbeef}));
  out.put_bool(true);
  out.put_bool(false);
  out.put_string("ab");
  out.put_optional(std::nullopt);
  const std::string expected{
      "\x08\x07\x06\x05\x04\x03\x02\x01"
      "\xef\xbe\xad\xde\x00\x00\xf8\x7f"
      "\x01\x00"
      "\x02\x00\x00\x00\x00\x00\x00\x00"
      "ab"
      "\x00",
      8 + 8 + 2 + 8 + 2 + 1};
  EXPECT_EQ(out.bytes(), expected);
}

TEST(Bytes, SizesBoolsStringsAndEmptiesRoundTrip) {
  const std::string with_nul("a\0b\xff", 4);
  const std::vector<std::string> strings{"", "alpha", with_nul, std::string(300, 'x')};
  ByteWriter out;
  out.put_size(0);
  out.put_size(std::numeric_limits<std::uint64_t>::max());
  out.put_bool(true);
  out.put_bool(false);
  out.put_string("");
  out.put_string(with_nul);
  out.put_string("h_ref \xce\xb8");  // UTF-8.
  out.put_optional(std::nullopt);
  out.put_doubles(std::vector<double>{});
  out.put_strings({});
  out.put_strings(strings);

  ByteReader in(out.bytes());
  EXPECT_EQ(in.get_size(), 0u);
  EXPECT_EQ(in.get_size(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_TRUE(in.get_bool());
  EXPECT_FALSE(in.get_bool());
  EXPECT_EQ(in.get_string(), "");
  EXPECT_EQ(in.get_string(), with_nul);
  EXPECT_EQ(in.get_string(), "h_ref \xce\xb8");
  EXPECT_FALSE(in.get_optional().has_value());
  EXPECT_TRUE(in.get_doubles().empty());
  EXPECT_TRUE(in.get_strings().empty());
  EXPECT_FALSE(in.done());
  EXPECT_EQ(in.get_strings(), strings);
  EXPECT_TRUE(in.done());
  EXPECT_EQ(in.offset(), out.bytes().size());
  EXPECT_EQ(in.remaining(), 0u);
}

TEST(Bytes, TakeHandsOverTheBytesAndEmptiesTheWriter) {
  ByteWriter out;
  out.put_size(7);
  const std::string first = out.take();
  EXPECT_EQ(first.size(), 8u);
  EXPECT_TRUE(out.bytes().empty());
  out.put_bool(true);
  EXPECT_EQ(out.take(), std::string(1, '\1'));
  ByteReader in(first);
  EXPECT_EQ(in.get_size(), 7u);
}

TEST(Bytes, ReadingPastTheEndNamesWhatWasWantedWhereAndWhatIsLeft) {
  ByteWriter out;
  out.put_size(1);
  const std::string bytes = out.bytes() + "abc";
  ByteReader in(bytes);
  in.get_size();
  EXPECT_EQ(message_of([&] { in.get_double(); }),
            "corrupt message: 8 bytes wanted at offset 8, 3 left");
  ByteReader empty{std::string_view()};
  EXPECT_EQ(message_of([&] { empty.get_bool(); }),
            "corrupt message: 1 bytes wanted at offset 0, 0 left");
  EXPECT_THROW(ByteReader(bytes.substr(0, 7)).get_size(), Error);
}

TEST(Bytes, ABoolByteOtherThanZeroOrOneIsRefused) {
  for (const unsigned char bad : {2, 0x10, 0xff}) {
    const std::string bytes{"\x01", 1};
    const std::string corrupt = bytes + static_cast<char>(bad);
    ByteReader in(corrupt);
    EXPECT_TRUE(in.get_bool());
    EXPECT_EQ(
        message_of([&] { in.get_bool(); }),
        "corrupt message: bool byte " + std::to_string(bad) + " at offset 1 is neither 0 nor 1");
    // The flag of an optional too.
    EXPECT_THROW(ByteReader(corrupt.substr(1)).get_optional(), Error);
  }
}

TEST(Bytes, SizesLongerThanWhatIsLeftAreRefusedBeforeAnyAllocation) {
  // 2^61 doubles are 2^64 bytes: a size check that multiplied would overflow to 0.
  for (const std::uint64_t size :
       {std::uint64_t{9}, std::uint64_t{1} << 61, std::numeric_limits<std::uint64_t>::max()}) {
    ByteWriter out;
    out.put_size(size);
    out.put_string("12345678");  // 16 bytes follow the size.
    const std::string& bytes = out.bytes();
    EXPECT_THAT(message_of([&] { ByteReader(bytes).get_doubles(); }),
                StartsWith("corrupt message: size " + std::to_string(size) + " at offset 0"));
    EXPECT_THROW(ByteReader(bytes).get_strings(), Error);
    if (size > 16) {
      EXPECT_THROW(ByteReader(bytes).get_string(), Error);
    }
    EXPECT_THROW(ByteReader(bytes).get_count(8), Error);
  }
  // Exactly what is left is accepted.
  ByteWriter out;
  out.put_size(2);
  out.put_double(1.0);
  out.put_double(2.0);
  ByteReader in(out.bytes());
  EXPECT_EQ(in.get_doubles(), (std::vector<double>{1.0, 2.0}));
  EXPECT_TRUE(in.done());
}

TEST(Bytes, ExpectDoneNamesTheBytesLeftOver) {
  ByteWriter out;
  out.put_size(3);
  out.put_bool(false);
  ByteReader in(out.bytes());
  EXPECT_FALSE(in.done());
  in.get_size();
  EXPECT_EQ(message_of([&] { in.expect_done(); }),
            "corrupt message: 1 bytes left over at offset 8");
  EXPECT_FALSE(in.get_bool());
  EXPECT_NO_THROW(in.expect_done());
}

TEST(Bytes, FailThrowsACorruptMessageError) {
  EXPECT_EQ(message_of([] { ByteReader::fail("x"); }), "corrupt message: x");
  EXPECT_THROW(ByteReader::fail("x"), Error);
}

TEST(Bytes, EveryTruncationOfAMessageThrowsAndNeverOverReads) {
  ByteWriter out;
  out.put_double(-0.0);
  out.put_bool(true);
  out.put_string("name");
  out.put_optional(2.5);
  out.put_doubles(awkward_doubles());
  out.put_strings({"a", "", "bc"});
  out.put_size(42);
  const std::string bytes = out.take();
  const auto read_all = [](ByteReader& in) {
    in.get_double();
    in.get_bool();
    in.get_string();
    in.get_optional();
    in.get_doubles();
    in.get_strings();
    in.get_size();
  };
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    const auto copy = prefix(bytes, cut);
    ByteReader in(std::string_view(copy.get(), cut));
    EXPECT_THAT(message_of([&] { read_all(in); }), StartsWith("corrupt message: "))
        << "cut at " << cut;
  }
  ByteReader in(bytes);
  read_all(in);
  EXPECT_TRUE(in.done());
}

}  // namespace bytes_test
}  // namespace
}  // namespace smc
