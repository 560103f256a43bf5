#pragma once
// The periodogram of a real sequence, for the chatter metric. Internal to the simulator.

#include <cstddef>

namespace smc::detail {

/// power[k] = |X_k|² for k = 0..N/2, where X_k = Σ_j x_j e^{−2πijk/N} is the discrete Fourier
/// transform of the N real values x (N a power of two, at least 2). A radix-2 transform of the
/// N/2 complex values x_{2j} + i x_{2j+1}, then the split into the real sequence's spectrum.
/// The tables of each length are computed once per thread and kept; nothing is allocated when a
/// length comes again.
void power_spectrum(const double* x, std::size_t N, double* power);

}  // namespace smc::detail
