#include "compose/plots.h"

#include <smc/error.h>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace smc::compose {

namespace {

// A gnuplot single-quoted string.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'')
      out += "''";
    else
      out += c;
  }
  return out + "'";
}

std::string shell_quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

// One PNG with a panel per series; `series` draws each panel's plot command.
void figure(std::ostream& g, const std::string& file, const std::string& title, std::size_t panels,
            const std::function<void(std::size_t)>& series) {
  const std::size_t cols = panels > 4 ? 2 : 1;
  const std::size_t rows = (panels + cols - 1) / cols;
  g << "set output " << quoted(file) << "\n"
    << "set terminal pngcairo size " << 640 * cols << "," << std::max<std::size_t>(260 * rows, 360)
    << " font 'Sans,9'\n"
    << "set multiplot layout " << rows << "," << cols << " title " << quoted(title) << "\n";
  for (std::size_t i = 0; i < panels; ++i) series(i);
  g << "unset multiplot\nset output\n";
}

}  // namespace

PlotLayout plot_layout(const Trajectory& t, const PlantInfo& info, std::size_t refs,
                       const std::string& title) {
  PlotLayout l;
  l.title = title;
  int c = 1;
  for (const auto& name : info.state_names) l.states.emplace_back(name, c++);
  for (const auto& name : info.input_names) l.inputs.emplace_back(name, c++);
  const int sliding = static_cast<int>(t.columns.size()) - c - static_cast<int>(refs) -
                      static_cast<int>(info.input_names.size());
  for (int i = 0; i < sliding; ++i)
    l.sliding.emplace_back(t.columns[static_cast<std::size_t>(c)], c), ++c;
  for (std::size_t r = 0; r < refs; ++r) {
    const std::string ref = t.columns[static_cast<std::size_t>(c)];
    const std::string out = ref.substr(4);
    for (const auto& [name, col] : l.states) {
      if (name == out) l.tracking.emplace_back(col, c);
    }
    l.tracking_names.push_back(out);
    ++c;
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < info.input_names.size(); ++j) {
    l.actual.emplace_back(info.input_names[j], c++);
    l.limits.emplace_back(info.input_min.empty() ? -inf : info.input_min[j],
                          info.input_max.empty() ? inf : info.input_max[j]);
  }
  return l;
}

std::filesystem::path find_gnuplot() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::stringstream folders(path);
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    if (folder.empty()) continue;
    const std::filesystem::path candidate = std::filesystem::path(folder) / "gnuplot";
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
  }
  return {};
}

std::vector<std::string> render_plots(const std::filesystem::path& dir, const std::string& csv_name,
                                      const PlotLayout& l, std::string& note) {
  const std::filesystem::path gnuplot = find_gnuplot();
  if (gnuplot.empty()) {
    note = "gnuplot is not on PATH: no figures were drawn (scripts/setup.sh installs it)";
    return {};
  }
  std::vector<std::string> files;
  std::ostringstream g;
  g << "set datafile separator ','\nset datafile columnheaders\nset key top right\nset grid\nset "
       "autoscale xfixmin\nset autoscale xfixmax\nset offsets 0, 0, graph 0.05, graph 0.05\nset "
       "xlabel 't [s]'\n";
  const std::string data = quoted(csv_name);
  const auto line = [&](int col, const std::string& title) {
    return data + " using 1:" + std::to_string(col + 1) + " with lines title " + quoted(title);
  };
  const auto simple = [&](const std::string& file, const std::string& title,
                          const std::vector<std::pair<std::string, int>>& series) {
    if (series.empty()) return;
    figure(g, file, title, series.size(),
           [&](std::size_t i) { g << "plot " << line(series[i].second, series[i].first) << "\n"; });
    files.push_back(file);
  };
  simple("commanded_inputs.png", l.title + ": commanded inputs", l.inputs);
  figure(g, "actual_inputs.png", l.title + ": inputs acting on the plant", l.actual.size(),
         [&](std::size_t i) {
           g << "plot " << line(l.actual[i].second, l.actual[i].first);
           for (double limit : {l.limits[i].first, l.limits[i].second}) {
             if (std::isfinite(limit)) g << ", " << limit << " with lines dt 2 lc 'gray' notitle";
           }
           g << "\n";
         });
  files.push_back("actual_inputs.png");
  simple("states.png", l.title + ": states", l.states);
  simple("sliding.png", l.title + ": sliding variables", l.sliding);
  if (!l.tracking.empty()) {
    figure(g, "tracking.png", l.title + ": tracking", 2 * l.tracking.size(), [&](std::size_t i) {
      const auto [out, ref] = l.tracking[i / 2];
      const std::string& name = l.tracking_names[i / 2];
      if (i % 2 == 0) {
        g << "plot " << line(out, name) << ", " << line(ref, "command") << "\n";
      } else {
        g << "plot " << data << " using 1:($" << out + 1 << "-$" << ref + 1 << ") with lines title "
          << quoted(name + " - command") << "\n";
      }
    });
    files.push_back("tracking.png");
  }
  const std::filesystem::path script = dir / "plots.gp";
  {
    std::ofstream out(script);
    out << g.str();
    if (!out) throw Error("cannot write the gnuplot script '" + script.string() + "'");
  }
  const std::filesystem::path log = dir / "plots.log";
  const std::string command = "cd " + shell_quoted(dir.string()) + " && " +
                              shell_quoted(gnuplot.string()) + " plots.gp > plots.log 2>&1";
  const int status = std::system(command.c_str());
  std::string message;
  {
    std::ifstream in(log);
    std::ostringstream text;
    text << in.rdbuf();
    message = text.str();
  }
  std::error_code ec;
  std::filesystem::remove(script, ec);
  std::filesystem::remove(log, ec);
  if (status != 0) {
    throw Error("gnuplot failed drawing the figures (exit status " + std::to_string(status) +
                "): " + message);
  }
  return files;
}

}  // namespace smc::compose
