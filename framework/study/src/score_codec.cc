#include <smc/study/score_codec.h>

#include <smc/base/bytes.h>
#include <smc/core/result_codec.h>
#include <cstdint>
#include <optional>
#include <vector>

// Each struct is taken apart with a structured binding, encoder and decoder alike: a field
// added to it makes this file fail to compile until it is encoded here.

namespace smc::study {
namespace {

void put_optionals(ByteWriter& out, const std::vector<std::optional<double>>& values) {
  out.put_size(values.size());
  for (const std::optional<double>& v : values) out.put_optional(v);
}

std::vector<std::optional<double>> get_optionals(ByteReader& in) {
  const std::uint64_t n = in.get_count(1);  // Each is a flag at least.
  std::vector<std::optional<double>> values;
  values.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) values.push_back(in.get_optional());
  return values;
}

}  // namespace

void encode(ByteWriter& out, const ScenarioScore& score) {
  const auto& [name, failure, objective, terms, values, margins, settling] = score;
  out.put_string(name);
  out.put_string(failure);
  out.put_double(objective);
  put_optionals(out, terms);
  put_optionals(out, values);
  out.put_doubles(margins);
  smc::encode(out, settling);
}

ScenarioScore decode_score(ByteReader& in) {
  ScenarioScore score;
  auto& [name, failure, objective, terms, values, margins, settling] = score;
  name = in.get_string();
  failure = in.get_string();
  objective = in.get_double();
  terms = get_optionals(in);
  values = get_optionals(in);
  margins = in.get_doubles();
  settling = smc::decode_settling(in);
  return score;
}

void encode(ByteWriter& out, const Flight& flight) {
  const auto& [failure, result, settling, design] = flight;
  out.put_string(failure);
  smc::encode(out, result);
  smc::encode(out, settling);
  out.put_string(design);
}

Flight decode_flight(ByteReader& in) {
  Flight flight;
  auto& [failure, result, settling, design] = flight;
  failure = in.get_string();
  result = smc::decode_result(in);
  settling = smc::decode_settling(in);
  design = in.get_string();
  return flight;
}

}  // namespace smc::study
