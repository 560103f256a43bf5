#pragma once
// Checks shared by the byte-codec tests: a value's encoding, and that every truncation of an
// encoding is refused as a corrupt message.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/bytes.h>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>

#include "support/expect.h"

namespace smc::test {

/// The bytes of `encode(writer, value)`.
template <typename T>
std::string encoded(const T& value) {
  ByteWriter out;
  encode(out, value);
  return out.take();
}

/// Decodes every proper prefix of `bytes` from an exact-size copy (ASan catches an
/// over-read): each must throw a corrupt-message Error.
template <typename Decode>
void expect_every_truncation_throws(const std::string& bytes, Decode decode) {
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    auto copy = std::make_unique<char[]>(cut == 0 ? 1 : cut);
    std::memcpy(copy.get(), bytes.data(), cut);
    ByteReader in(std::string_view(copy.get(), cut));
    EXPECT_THAT(message_of([&] { decode(in); }), ::testing::StartsWith("corrupt message: "))
        << "cut at " << cut << " of " << bytes.size();
  }
}

}  // namespace smc::test
