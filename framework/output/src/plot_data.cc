#include <smc/output/plot_data.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <algorithm>
#include <charconv>
#include <fstream>

namespace smc::output {

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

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

namespace {

// The rows of a trajectory with each tracking error appended, one at a time into `row`.
struct ErrorRows {
  const PlotData& d;
  const std::vector<std::pair<int, int>>& tracking;
  Eigen::Index cols;
  Eigen::VectorXd row;

  ErrorRows(const PlotData& d, const std::vector<std::pair<int, int>>& tracking)
      : d(d),
        tracking(tracking),
        cols(d.data.cols()),
        row(cols + static_cast<Eigen::Index>(tracking.size())) {}

  void full(Eigen::Index r) {
    row.head(cols) = d.data.row(r).transpose();
    for (std::size_t k = 0; k < tracking.size(); ++k) {
      row(cols + static_cast<Eigen::Index>(k)) =
          d.data(r, tracking[k].first) - d.data(r, tracking[k].second);
    }
  }
};

// The min/max envelope of rows [start, stop): each column's extremes in the order they came,
// at the bucket's first and last instants, into `first` and `second`.
void bucket_envelope(ErrorRows& rows, Eigen::Index start, Eigen::Index stop, Eigen::VectorXd& first,
                     Eigen::VectorXd& second) {
  const Eigen::Index width = rows.row.size();
  Eigen::VectorXd low(width), high(width);
  Eigen::VectorXi low_at(width), high_at(width);
  const Eigen::VectorXd& row = rows.row;
  rows.full(start);
  low = row;
  high = row;
  low_at.setZero();
  high_at.setZero();
  for (Eigen::Index r = start + 1; r < stop; ++r) {
    rows.full(r);
    for (Eigen::Index c = 1; c < width; ++c) {
      if (row(c) < low(c)) {
        low(c) = row(c);
        low_at(c) = static_cast<int>(r - start);
      }
      if (row(c) > high(c)) {
        high(c) = row(c);
        high_at(c) = static_cast<int>(r - start);
      }
    }
  }
  // A monotone stretch is then drawn along its samples, not as a step per bucket.
  for (Eigen::Index c = 1; c < width; ++c) {
    const bool low_first = low_at(c) <= high_at(c);
    first(c) = low_first ? low(c) : high(c);
    second(c) = low_first ? high(c) : low(c);
  }
  first(0) = rows.d.data(start, 0);
  second(0) = rows.d.data(stop - 1, 0);
}

}  // namespace

PlotData plot_rows(const PlotData& d, const std::vector<std::pair<int, int>>& tracking) {
  const Eigen::Index rows = d.data.rows();
  const Eigen::Index width = d.data.cols() + static_cast<Eigen::Index>(tracking.size());
  PlotData out;
  out.columns = d.columns;
  for (std::size_t k = 0; k < tracking.size(); ++k) out.columns.push_back("e" + std::to_string(k));
  ErrorRows all(d, tracking);
  Eigen::Index written = 0;
  const auto write = [&](const Eigen::VectorXd& v) { out.data.row(written++) = v.transpose(); };
  if (rows <= 2 * kPlotBuckets) {
    out.data.resize(rows, width);
    for (Eigen::Index r = 0; r < rows; ++r) {
      all.full(r);
      write(all.row);
    }
    return out;
  }
  const Eigen::Index bucket = (rows + kPlotBuckets - 1) / kPlotBuckets;
  out.data.resize(2 * ((rows + bucket - 1) / bucket) + 1, width);
  Eigen::VectorXd first(width), second(width);
  for (Eigen::Index start = 0; start < rows; start += bucket) {
    bucket_envelope(all, start, std::min(rows, start + bucket), first, second);
    write(first);
    write(second);
  }
  all.full(rows - 1);  // The last instant exactly.
  write(all.row);
  return out;
}

void write_plot_file(const std::filesystem::path& file, const PlotData& rows) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(rows.data.data()),
            static_cast<std::streamsize>(rows.data.size() * sizeof(double)));
  if (!out) throw Error("cannot write the plot data '" + file.string() + "'");
}

std::string plot_file_format(std::size_t columns) {
  return "binary format=\"%" + std::to_string(columns) + "double\"";
}

}  // namespace smc::output
