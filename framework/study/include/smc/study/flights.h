#pragma once
/// @file flights.h
/// One problem flown many times at other values of a few numeric keys: what a Monte Carlo
/// sample, a tuner's scenario and a comparison's cell fly. The study loops know only this
/// interface; the configuration layer implements it on a prepared configuration.

#include <smc/study/flight.h>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace smc::study {

/// How a study treats a plant parameter it varies.
enum class StudyDesign {
  kNominal,     ///< Designed once on the nominal model; the truth varies.
  kRedesigned,  ///< Redesigned per scenario or sample on the perturbed model.
};

/// A problem flown at values of its keys.
class Flights {
 public:
  virtual ~Flights() = default;
  /// The keys the values are given for, in order.
  virtual const std::vector<std::string>& keys() const = 0;
  /// True when a noise seed changes the flight (the problem has measurement noise).
  virtual bool noisy() const = 0;
  /// Flies with the keys at `values` (metrics only), the measurement noise seeded by
  /// `noise_seed` when given (and noisy()). Safe to call from several threads at once. Any
  /// failure (a design that is impossible, a plant that refuses a value) is the flight's
  /// `failure`, never an exception.
  virtual Flight fly(const std::vector<double>& values,
                     std::optional<std::int64_t> noise_seed = std::nullopt) const = 0;
};

/// The noise seed of item `index` (a scenario, a sample) of a study seeded with `seed`, below
/// 2^53 so that it reads back exactly from a configuration: splitmix64 of the pair, so items
/// see different noise, and the same noise for a seed whatever the thread count.
std::int64_t noise_seed(std::uint64_t seed, std::size_t index);

}  // namespace smc::study
