#pragma once
/// @file samples_csv.h
/// samples.csv of a Monte Carlo run: a header, then one line per sample in sample order, every
/// double written so that it reads back to the same bits; and the file read back to resume.

#include <smc/study/montecarlo.h>
#include <filesystem>
#include <string>
#include <vector>

#include <smc/compose/montecarlo_run.h>

namespace smc::report {

/// The header line of samples.csv (with its newline).
std::string samples_header(const compose::MonteCarloJob& job);
/// One line of samples.csv (with its newline).
std::string sample_line(const study::SampleRecord& record);
/// Reads samples.csv back: every complete line whose index follows the previous one, from 0
/// (a torn last line is dropped), each checked against the plan's draw.
/// @throws Error when the header is not this job's, or a line does not parse or is not this
///         plan's sample.
std::vector<study::SampleRecord> read_samples(const compose::MonteCarloJob& job,
                                              const std::filesystem::path& file);

}  // namespace smc::report
