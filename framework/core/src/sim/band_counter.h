#pragma once
// The band-crossing rule of band_crossings() (metrics.h), one sample at a time, for the
// callers that count several spans in one pass. Internal to the simulator.

namespace smc::detail {

/// Counts the switches of a signal between the two sides outside ±band: a sample inside the
/// band changes nothing; one outside it on the other side from the last outside sample counts.
struct BandCounter {
  int side = 0;  ///< +1 last seen above +band, −1 below −band, 0 not yet out of the band.
  long long switches = 0;

  void add(double v, double band) {
    const int now = v > band ? 1 : (v < -band ? -1 : 0);
    if (now == 0) return;
    if (side != 0 && now != side) ++switches;
    side = now;
  }
};

}  // namespace smc::detail
