#include <smc/compose/plot_data.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <charconv>
#include <fstream>

namespace smc::compose {

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      cell += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  out.push_back(cell);
  return out;
}

PlotData read_trajectory_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  PlotData d;
  std::string line;
  if (!in || !std::getline(in, line)) throw Error("'" + file.string() + "' is empty or unreadable");
  d.columns = csv_fields(line);
  const Eigen::Index n = static_cast<Eigen::Index>(d.columns.size());
  std::vector<double> values;
  long long row = 0;
  while (std::getline(in, line)) {
    ++row;
    const char* p = line.data();
    const char* end = line.data() + line.size();
    for (Eigen::Index c = 0; c < n; ++c) {
      double v = 0.0;
      const std::from_chars_result r = std::from_chars(p, end, v);
      if (r.ec != std::errc() || (c + 1 < n && (r.ptr == end || *r.ptr != ','))) {
        throw Error("'" + file.string() + "' line " + std::to_string(row + 1) + ": column " +
                    std::to_string(c + 1) + " is not a number");
      }
      values.push_back(v);
      p = r.ptr + (c + 1 < n ? 1 : 0);
    }
  }
  d.data = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), static_cast<Eigen::Index>(row), n);
  return d;
}

std::string plot_csv(const PlotData& d, const std::vector<std::pair<int, int>>& tracking) {
  const Eigen::Index rows = d.data.rows();
  const Eigen::Index cols = d.data.cols();
  const Eigen::Index width = cols + static_cast<Eigen::Index>(tracking.size());
  std::string out;
  for (std::size_t c = 0; c < d.columns.size(); ++c) out += (c ? ",c" : "c") + std::to_string(c);
  for (std::size_t k = 0; k < tracking.size(); ++k) out += ",e" + std::to_string(k);
  out += '\n';
  Eigen::VectorXd row(width);
  const auto full = [&](Eigen::Index r) {
    row.head(cols) = d.data.row(r).transpose();
    for (std::size_t k = 0; k < tracking.size(); ++k) {
      row(cols + static_cast<Eigen::Index>(k)) =
          d.data(r, tracking[k].first) - d.data(r, tracking[k].second);
    }
  };
  const auto write = [&](const Eigen::VectorXd& v) {
    for (Eigen::Index c = 0; c < width; ++c) {
      if (c) out += ',';
      append_round_trip(out, v(c));
    }
    out += '\n';
  };
  if (rows <= 2 * kPlotBuckets) {
    for (Eigen::Index r = 0; r < rows; ++r) {
      full(r);
      write(row);
    }
    return out;
  }
  const Eigen::Index bucket = (rows + kPlotBuckets - 1) / kPlotBuckets;
  Eigen::VectorXd low(width), high(width);
  for (Eigen::Index start = 0; start < rows; start += bucket) {
    const Eigen::Index stop = std::min(rows, start + bucket);
    full(start);
    low = row;
    high = row;
    for (Eigen::Index r = start + 1; r < stop; ++r) {
      full(r);
      low = low.cwiseMin(row);
      high = high.cwiseMax(row);
    }
    const double t = d.data(start, 0);
    low(0) = t;
    high(0) = t;
    write(low);
    write(high);
  }
  full(rows - 1);  // The last instant exactly.
  write(row);
  return out;
}

}  // namespace smc::compose
