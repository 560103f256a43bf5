#pragma once
/// @file score_codec.h
/// Bit-exact encoding of a scenario's score and flight (smc/base/bytes.h and
/// smc/core/result_codec.h), to send them between processes of one binary (MPI ranks). Every
/// field is encoded, doubles bitwise.
///
/// A field added to ScenarioScore or Flight must be added here too: the codec takes each struct
/// apart with a structured binding, so that it stops compiling until then.

#include <smc/study/flight.h>

namespace smc {
class ByteWriter;
class ByteReader;
}  // namespace smc

namespace smc::study {

/// Appends name, failure, objective, every term and value (optional each), every margin and the
/// settling. Throws only std::bad_alloc.
void encode(ByteWriter& out, const ScenarioScore& score);

/// Reads a ScenarioScore that encode() wrote, and leaves `in` after it.
/// @throws Error "corrupt message: ..." for a truncated message or a bad bool.
ScenarioScore decode_score(ByteReader& in);

/// Appends failure, the whole result (smc::encode) and the settling. Throws only std::bad_alloc.
void encode(ByteWriter& out, const Flight& flight);

/// Reads a Flight that encode() wrote, and leaves `in` after it.
/// @throws Error "corrupt message: ..." for a truncated message, a bad bool, or a result that
///         smc::decode_result refuses.
Flight decode_flight(ByteReader& in);

}  // namespace smc::study
