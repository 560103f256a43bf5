#pragma once
/// @file result_codec.h
/// Bit-exact encoding of a run's result and verdict (smc/base/bytes.h), to send them between
/// processes of one binary (MPI ranks). Every field is encoded, doubles bitwise.
///
/// A field added to SimulationResult, Trajectory, Metrics, ErrorMetrics, InputMetrics,
/// SlidingMetrics, Settling, RequirementCheck or Verdict must be added here too: the codec
/// takes each struct apart with a structured binding, so that it stops compiling until then.

#include <smc/core/simulation.h>
#include <smc/core/verdict.h>

namespace smc {

class ByteWriter;
class ByteReader;

/// Appends every field of `result` (outcome as its integer value, the trajectory's matrix
/// row-major with its size, every metric). Throws only std::bad_alloc.
void encode(ByteWriter& out, const SimulationResult& result);

/// Reads a result that encode() wrote, and leaves `in` after it.
/// @throws Error "corrupt message: ..." for a truncated message, an unknown outcome, a bad
///         bool, or a matrix whose size disagrees with its data.
SimulationResult decode_result(ByteReader& in);

/// Appends settled, reason and excess. Throws only std::bad_alloc.
void encode(ByteWriter& out, const Settling& settling);

/// Reads a Settling that encode() wrote, and leaves `in` after it.
/// @throws Error "corrupt message: ..." for a truncated message or a bad bool.
Settling decode_settling(ByteReader& in);

/// Appends completed, the settling, every requirement check (text, value, met) and
/// requirements_met. Throws only std::bad_alloc.
void encode(ByteWriter& out, const Verdict& verdict);

/// Reads a Verdict that encode() wrote, and leaves `in` after it.
/// @throws Error "corrupt message: ..." for a truncated message or a bad bool.
Verdict decode_verdict(ByteReader& in);

}  // namespace smc
