#include <smc/compose/plots.h>

#include <smc/base/error.h>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include <smc/compose/gnuplot.h>

namespace smc::compose {

namespace {

using Text = std::string;

Text str(const std::string& text) {
  return gnuplot_string(text);
}

Text label(const PlotSeries& s) {
  return str(s.unit.empty() ? s.name : s.name + " [" + s.unit + "]");
}

// The script of one PNG with a panel per series; `panel` writes each panel's commands.
std::string figure(const std::string& file, const std::string& title, std::size_t panels,
                   const std::function<void(std::ostream&, std::size_t)>& panel) {
  std::ostringstream g;
  const std::size_t cols = panels > 4 ? 2 : 1;
  const std::size_t rows = (panels + cols - 1) / cols;
  // noenhanced: names are printed literally (no subscripts from '_', no '@' or '{}' markup).
  g << "set terminal pngcairo noenhanced size " << 640 * cols << ","
    << std::max<std::size_t>(260 * rows, 360) << " font 'Sans,9'\n"
    << "set output " << str(file) << "\n"
    << "set datafile separator ','\nset datafile columnheaders\nset key top right\nset grid\n"
    << "set autoscale xfixmin\nset autoscale xfixmax\nset xlabel 't [s]'\n"
    << "set multiplot layout " << rows << "," << cols << " title " << str(title) << "\n";
  for (std::size_t i = 0; i < panels; ++i) panel(g, i);
  g << "unset multiplot\nset output\n";
  return g.str();
}

}  // namespace

PlotLayout plot_layout(const Trajectory& t, const PlantInfo& info, std::size_t refs,
                       const std::string& title) {
  PlotLayout l;
  l.title = title;
  const auto unit = [](const std::vector<std::string>& units, std::size_t i) {
    return i < units.size() ? units[i] : std::string();
  };
  int c = 1;
  for (std::size_t i = 0; i < info.state_names.size(); ++i) {
    l.states.push_back({info.state_names[i], unit(info.state_units, i), c++});
  }
  for (std::size_t j = 0; j < info.input_names.size(); ++j) {
    l.inputs.push_back({info.input_names[j], unit(info.input_units, j), c++});
  }
  const int sliding = static_cast<int>(t.columns.size()) - c - static_cast<int>(refs) -
                      static_cast<int>(info.input_names.size());
  for (int i = 0; i < sliding; ++i) {
    l.sliding.push_back({t.columns[static_cast<std::size_t>(c)], "", c});
    ++c;
  }
  for (std::size_t r = 0; r < refs; ++r) {
    const std::string out = t.columns[static_cast<std::size_t>(c)].substr(4);  // "ref_<state>".
    for (const PlotSeries& s : l.states) {
      if (s.name == out) {
        l.tracking.emplace_back(s.column, c);
        l.tracking_outputs.push_back(s);
      }
    }
    ++c;
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < info.input_names.size(); ++j) {
    l.actual.push_back({info.input_names[j], unit(info.input_units, j), c++});
    l.limits.emplace_back(info.input_min.empty() ? -inf : info.input_min[j],
                          info.input_max.empty() ? inf : info.input_max[j]);
  }
  return l;
}

std::vector<std::string> render_plots(const std::filesystem::path& dir, const std::string& csv_name,
                                      const PlotLayout& l, std::string& note) {
  const std::filesystem::path gnuplot = find_gnuplot();
  if (gnuplot.empty()) {
    note = "gnuplot is not on PATH: no figures were drawn (scripts/setup.sh installs it)";
    return {};
  }
  const Text data = str(csv_name);
  const auto line = [&](int col, const Text& title) {
    return data + " using 1:" + std::to_string(col + 1) + " with lines title " + title;
  };
  std::vector<std::pair<std::string, std::string>> figures;  // file, script.
  const auto simple = [&](const std::string& file, const std::string& title,
                          const std::vector<PlotSeries>& series) {
    if (series.empty()) return;
    figures.emplace_back(file, figure(file, title, series.size(), [&](std::ostream& g, auto i) {
                           g << "set ylabel " << label(series[i]) << "\n"
                             << "plot " << line(series[i].column, str(series[i].name)) << "\n";
                         }));
  };
  simple("commanded_inputs.png", l.title + ": commanded inputs", l.inputs);
  if (!l.actual.empty()) {
    figures.emplace_back("actual_inputs.png",
                         figure("actual_inputs.png", l.title + ": inputs acting on the plant",
                                l.actual.size(), [&](std::ostream& g, std::size_t i) {
                                  g << "set ylabel " << label(l.actual[i]) << "\n"
                                    << "plot " << line(l.actual[i].column, str(l.actual[i].name));
                                  for (double limit : {l.limits[i].first, l.limits[i].second}) {
                                    if (std::isfinite(limit)) {
                                      g << ", " << limit << " with lines dt 2 lc 'gray' notitle";
                                    }
                                  }
                                  g << "\n";
                                }));
  }
  simple("states.png", l.title + ": states", l.states);
  simple("sliding.png", l.title + ": sliding variables", l.sliding);
  if (!l.tracking.empty()) {
    figures.emplace_back("tracking.png",
                         figure("tracking.png", l.title + ": tracking", 2 * l.tracking.size(),
                                [&](std::ostream& g, std::size_t i) {
                                  const auto [out, ref] = l.tracking[i / 2];
                                  const PlotSeries& s = l.tracking_outputs[i / 2];
                                  g << "set ylabel " << label(s) << "\n";
                                  if (i % 2 == 0) {
                                    g << "plot " << line(out, str(s.name)) << ", "
                                      << line(ref, str("command")) << "\n";
                                  } else {
                                    g << "plot " << data << " using 1:($" << out + 1 << "-$"
                                      << ref + 1 << ") with lines title "
                                      << str(s.name + " - command") << "\n";
                                  }
                                }));
  }

  std::vector<GnuplotJob> jobs;
  for (const auto& [file, script] : figures) {
    const std::string name = "." + file + ".gp";
    std::ofstream out(dir / name);
    out << script;
    if (!out) throw Error("cannot write the gnuplot script '" + (dir / name).string() + "'");
    jobs.push_back({name, file});
  }
  const std::vector<GnuplotOutcome> outcomes =
      run_gnuplot(gnuplot, dir, jobs, std::chrono::seconds(60));
  std::vector<std::string> written;
  std::vector<std::string> problems;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    std::error_code ec;
    std::filesystem::remove(dir / jobs[i].script, ec);
    if (outcomes[i].ok) {
      written.push_back(jobs[i].output);
    } else {
      std::filesystem::remove(dir / jobs[i].output, ec);  // No half-drawn figure.
      problems.push_back(jobs[i].output + " was not drawn: " + outcomes[i].message);
    }
  }
  if (!problems.empty()) {
    note.clear();
    for (const std::string& p : problems) note += (note.empty() ? "" : "; ") + p;
    note += " (the data in " + csv_name + " and summary.json are complete)";
  }
  return written;
}

}  // namespace smc::compose
