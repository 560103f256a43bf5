#pragma once
/// @file run_options.h
/// The run-time sections of a configuration: [simulation], [metrics] and the command signal
/// of [reference]. `smc design` and `smc simulate` validate them alike.

#include <smc/core/metrics.h>
#include <smc/core/plant.h>
#include <smc/core/reference.h>
#include <smc/core/simulation.h>
#include <smc/core/verdict.h>
#include <memory>
#include <string>

#include <smc/compose/config.h>

#include <smc/study/problem.h>

namespace smc::compose {

/// The index of the state `name`, for the key `key` of section `s`.
/// @throws ConfigError naming the nearest state and listing them all.
Eigen::Index state_of(const Section& s, const std::string& key, const std::string& name,
                      const PlantInfo& info);

/// The command signal of [reference] (`kind` and its keys) as a component choice, checked.
/// @throws ConfigError at the offending key.
study::Choice read_reference(const Section& reference);

/// [simulation] into `options`, validated against the plant (sizes, step and memory limits).
/// `x_op` is the operating state: states that initial_state leaves out start there, and the
/// state metrics measure from it (empty: the origin).
/// @throws ConfigError at the offending key.
void read_simulation(const Section& s, const PlantInfo& info, Eigen::Index commands,
                     SimulationOptions& options, const OperatingPoint& op = {});

/// [simulation.noise] (std and bias per state, by name or one per state; bandwidth_hz; seed):
/// the measurement error w. Empty when absent. @throws ConfigError at the offending key.
MeasurementNoise read_noise(const Section& simulation, const PlantInfo& info);

/// [simulation.disturbance] (input = "<name>" or C = [...], and a signal kind with its keys,
/// as [reference] takes them): the disturbance v. Empty when absent.
/// @throws ConfigError at the offending key.
Disturbance read_disturbance(const Section& simulation, const PlantInfo& info);

/// [metrics] into `metrics`. @throws ConfigError at the offending key.
void read_metrics(const Section& s, MetricOptions& metrics);

/// [settling] (window, error_band, rate_band) into the final window of `metrics` and `settle`.
/// @throws ConfigError at the offending key.
void read_settling(const Section& s, MetricOptions& metrics, SettleOptions& settle);

/// [requirements] (settled, bounds), each bound checked against the metric paths that a run
/// of this plant has (`layout`, from metric_layout()).
/// @throws ConfigError at the offending key, naming the nearest metric path.
Requirements read_requirements(const Section& s, const Metrics& layout);

}  // namespace smc::compose
