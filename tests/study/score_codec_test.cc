// The score and flight codec: every field of a ScenarioScore and a Flight survives bit-exactly
// (NaN payloads, −0.0, infinities, optionals that are none), and every truncation is an
// smc::Error. The result inside a Flight is checked field by field in
// tests/framework/result_codec_test.cc; here it must re-encode to the same bytes.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/bytes.h>
#include <smc/base/error.h>
#include <smc/core/result_codec.h>
#include <smc/study/score_codec.h>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "support/codec_checks.h"
#include "support/expect.h"

namespace smc::study {
namespace {
namespace score_codec_test {

using test::encoded;
using test::expect_every_truncation_throws;
using test::message_of;
using ::testing::StartsWith;

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}
const double kNanPayload = std::bit_cast<double>(std::uint64_t{0x7ff80000deadbeef});
const double kInf = std::numeric_limits<double>::infinity();

void expect_same(const std::vector<std::optional<double>>& a,
                 const std::vector<std::optional<double>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].has_value(), b[i].has_value()) << i;
    if (a[i]) {
      EXPECT_EQ(bits(*a[i]), bits(*b[i])) << i;
    }
  }
}

void expect_same(const Settling& a, const Settling& b) {
  const auto& [settled, reason, excess, steady_offset] = a;
  EXPECT_EQ(steady_offset, b.steady_offset);
  EXPECT_EQ(settled, b.settled);
  EXPECT_EQ(reason, b.reason);
  EXPECT_EQ(bits(excess), bits(b.excess));
}

ScenarioScore full_score() {
  ScenarioScore s;
  auto& [name, failure, objective, terms, values, margins, settling] = s;
  name = "gust";
  failure = "did not complete: x(2) left ±1e6 at t = 3";
  objective = kNanPayload;
  terms = {1.25, std::nullopt, -0.0, kInf};
  values = {std::nullopt, -kInf, 2.5};
  margins = {-1.0, 1e7, std::numeric_limits<double>::denorm_min(), kNanPayload};
  settling = {false, "h is 90.8 off its command over the final window (band 4)", 1e6};
  return s;
}

void expect_same(const ScenarioScore& a, const ScenarioScore& b) {
  const auto& [name, failure, objective, terms, values, margins, settling] = a;
  EXPECT_EQ(name, b.name);
  EXPECT_EQ(failure, b.failure);
  EXPECT_EQ(bits(objective), bits(b.objective));
  expect_same(terms, b.terms);
  expect_same(values, b.values);
  ASSERT_EQ(margins.size(), b.margins.size());
  for (std::size_t i = 0; i < margins.size(); ++i) EXPECT_EQ(bits(margins[i]), bits(b.margins[i]));
  expect_same(settling, b.settling);
}

Flight full_flight() {
  Flight f;
  auto& [failure, result, settling, design] = f;
  failure = "trim failed: no equilibrium near V = 250";
  design = "0123456789abcdef";
  result.outcome = Outcome::kPlantError;
  result.t_end = 1.5;
  result.message = "plant threw";
  result.trajectory.columns = {"t", "x1", "u1"};
  result.trajectory.data.resize(2, 3);
  result.trajectory.data << 0.0, kNanPayload, -0.0, 1.5, kInf, 3.0;
  ErrorMetrics e;
  e.name = "h";
  e.unit = "ft";
  e.max_abs = 4.0;
  e.max_rate_final = -0.0;
  result.metrics.tracking = {e};
  result.metrics.states = {e, e};
  result.metrics.inputs = {InputMetrics{"elevator", 0.25, 1.0, 2.0, 3.0, 0.5, 4.0, 0.125}};
  result.metrics.sliding = {SlidingMetrics{"s1", 12.0, 0.75}};
  result.metrics.reaching_time = 0.125;
  result.metrics.duration = 1.5;
  settling = {true, "", 0.5};
  return f;
}

std::string encoded_result(const SimulationResult& r) {
  ByteWriter out;
  smc::encode(out, r);
  return out.take();
}

void expect_same(const Flight& a, const Flight& b) {
  const auto& [failure, result, settling, design] = a;
  EXPECT_EQ(failure, b.failure);
  EXPECT_EQ(design, b.design);
  EXPECT_EQ(encoded_result(result), encoded_result(b.result));  // Bitwise, every field.
  EXPECT_EQ(result.outcome, b.result.outcome);
  EXPECT_EQ(result.trajectory.data.rows(), b.result.trajectory.data.rows());
  expect_same(settling, b.settling);
}

TEST(ScoreCodec, EveryFieldOfAScenarioScoreRoundTripsBitExact) {
  const ScenarioScore s = full_score();
  const std::string bytes = encoded(s);
  ByteReader in(bytes);
  const ScenarioScore back = decode_score(in);
  EXPECT_TRUE(in.done());
  expect_same(s, back);
  EXPECT_EQ(encoded(back), bytes);
  EXPECT_FALSE(back.terms[1].has_value());
  EXPECT_TRUE(std::signbit(*back.terms[2]));
}

TEST(ScoreCodec, ADefaultScoreWithEmptyVectorsRoundTrips) {
  const ScenarioScore s;
  const std::string bytes = encoded(s);
  ByteReader in(bytes);
  const ScenarioScore back = decode_score(in);
  EXPECT_TRUE(in.done());
  expect_same(s, back);
  EXPECT_TRUE(back.terms.empty() && back.values.empty() && back.margins.empty());
}

TEST(ScoreCodec, EveryFieldOfAFlightRoundTripsBitExact) {
  const Flight f = full_flight();
  const std::string bytes = encoded(f);
  ByteReader in(bytes);
  const Flight back = decode_flight(in);
  EXPECT_TRUE(in.done());
  expect_same(f, back);
  EXPECT_EQ(bits(back.result.trajectory.data(0, 1)), bits(kNanPayload));
  ASSERT_EQ(back.result.metrics.states.size(), 2u);
  EXPECT_EQ(back.result.metrics.states[1].unit, "ft");

  const Flight none;  // Defaults: no failure, an empty result.
  const std::string none_bytes = encoded(none);
  ByteReader none_in(none_bytes);
  expect_same(none, decode_flight(none_in));
  EXPECT_TRUE(none_in.done());
}

TEST(ScoreCodec, ScoresAndFlightsShareOneMessageInOrder) {
  ByteWriter out;
  encode(out, full_score());
  encode(out, full_flight());
  encode(out, ScenarioScore{});
  const std::string bytes = out.take();
  ByteReader in(bytes);
  expect_same(full_score(), decode_score(in));
  expect_same(full_flight(), decode_flight(in));
  expect_same(ScenarioScore{}, decode_score(in));
  EXPECT_NO_THROW(in.expect_done());
}

TEST(ScoreCodec, EveryTruncationOfAScoreOrFlightThrows) {
  expect_every_truncation_throws(encoded(full_score()), [](ByteReader& in) { decode_score(in); });
  expect_every_truncation_throws(encoded(full_flight()), [](ByteReader& in) { decode_flight(in); });
}

TEST(ScoreCodec, CorruptFlagsAndOutcomesInsideAreRefused) {
  // The flag of the first term follows name, failure, objective and the terms' size.
  std::string bytes = encoded(full_score());
  const std::size_t flag = 8 + 4 + 8 + full_score().failure.size() + 8 + 8;
  ASSERT_EQ(bytes[flag], '\1');
  bytes[flag] = '\3';
  ByteReader in(bytes);
  EXPECT_EQ(
      message_of([&] { decode_score(in); }),
      "corrupt message: bool byte 3 at offset " + std::to_string(flag) + " is neither 0 nor 1");
  // The result's outcome follows the failure string.
  std::string flight = encoded(full_flight());
  const std::size_t outcome = 8 + full_flight().failure.size();
  flight[outcome] = '\x09';
  ByteReader flight_in(flight);
  EXPECT_EQ(message_of([&] { decode_flight(flight_in); }), "corrupt message: outcome 9 at offset " +
                                                               std::to_string(outcome) +
                                                               " is not one of smc::Outcome");
}

}  // namespace score_codec_test
}  // namespace
}  // namespace smc::study
