#pragma once
/// @file plot_data.h
/// What the figures read: a run's trajectory reduced to what a panel can show. Above
/// 2 kPlotBuckets rows, each bucket of consecutive rows becomes two rows, at the bucket's first
/// and last instants, holding the minimum and the maximum of every column over the bucket in
/// the order they came: drawn as lines, that is the envelope a full-resolution plot shows at
/// pixel scale, so chatter stays visible (thinning to every k-th row would alias it into a
/// smooth curve) at a fraction of gnuplot's cost, and a monotone stretch (a transient) runs
/// along its samples instead of a step per bucket. Each
/// tracking error is a column of its own, since min(x) − min(r) is not min(x − r).

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace smc::output {

/// Buckets of a reduced trajectory: about one per pixel column of a 640 px panel (a min/max
/// pair each, so the envelope is exact at pixel scale).
inline constexpr long long kPlotBuckets = 500;

/// A trajectory as rows of numbers under named columns.
struct PlotData {
  std::vector<std::string> columns;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> data;
};

/// One CSV field as written: `text` itself, or quoted (RFC 4180, quotes doubled) when it holds
/// a comma, a quote or a newline. trajectory.csv, compare.csv and samples.csv write with it.
std::string csv_field(const std::string& text);

/// The fields of one CSV line (RFC 4180 quoting, as csv_field() writes them).
std::vector<std::string> csv_fields(const std::string& line);

/// Reads a trajectory.csv (a header of names, then rows of numbers).
/// @throws Error naming the file and line of anything that is not a number.
PlotData read_trajectory_csv(const std::filesystem::path& file);

/// What the figures read: `data`'s columns followed by one column per (output, ref) pair of
/// `tracking` holding output − ref ("e0", "e1", ...), whole up to 2 kPlotBuckets rows (point by
/// point), reduced to min/max buckets above (two rows per bucket, then the last instant
/// exactly).
PlotData plot_rows(const PlotData& data, const std::vector<std::pair<int, int>>& tracking);

/// Writes `rows` as gnuplot reads them fastest: native doubles, row after row, no header
/// (the columns are read with plot_file_format()). @throws Error when it cannot be written.
void write_plot_file(const std::filesystem::path& file, const PlotData& rows);

/// The gnuplot `binary format=...` clause of a plot file of `columns` columns.
std::string plot_file_format(std::size_t columns);

}  // namespace smc::output
