#pragma once
/// @file plot_data.h
/// What the figures read: a run's trajectory reduced to what a panel can show. Above
/// kPlotBuckets rows, each bucket of consecutive rows becomes two rows, the minimum and the
/// maximum of every column over the bucket at the bucket's first time: drawn as lines, that is
/// the envelope a full-resolution plot shows at pixel scale, so chatter stays visible (thinning
/// to every k-th row would alias it into a smooth curve) at a fraction of gnuplot's cost. Each
/// tracking error is a column of its own, since min(x) − min(r) is not min(x − r).

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace smc::compose {

/// Buckets of a reduced trajectory: about two per pixel column of a 640 px panel.
inline constexpr long long kPlotBuckets = 1000;

/// A trajectory as rows of numbers under named columns.
struct PlotData {
  std::vector<std::string> columns;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> data;
};

/// The fields of one CSV line (RFC 4180 quoting, as trajectory_csv() writes names).
std::vector<std::string> csv_fields(const std::string& line);

/// Reads a trajectory.csv (a header of names, then rows of numbers).
/// @throws Error naming the file and line of anything that is not a number.
PlotData read_trajectory_csv(const std::filesystem::path& file);

/// The CSV text the figures read: `data`'s columns followed by one column per (output, ref)
/// pair of `tracking` holding output − ref, reduced to min/max buckets above kPlotBuckets rows.
std::string plot_csv(const PlotData& data, const std::vector<std::pair<int, int>>& tracking);

}  // namespace smc::compose
