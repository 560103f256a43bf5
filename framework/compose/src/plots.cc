#include <smc/compose/plots.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <algorithm>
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

// A unit worth printing: none for the dimensionless "-" and "1".
bool has_unit(const std::string& unit) {
  return !unit.empty() && unit != "-" && unit != "1";
}

Text label(const PlotSeries& s, const std::string& prefix = "") {
  return str(prefix + (has_unit(s.unit) ? s.name + " [" + s.unit + "]" : s.name));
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
    << "set datafile separator ','\nset datafile columnheaders\n"
    // The legend sits in the top margin, off the data.
    << "set key tmargin right horizontal\nset grid\n"
    // 5% headroom, so that a curve at its extreme is not hidden by the border.
    << "set offsets graph 0, 0, 0.05, 0.05\n"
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
  // About 2500 points per curve: more than the pixels of a panel, a fraction of the cost.
  l.every = std::max<long long>(1, static_cast<long long>(t.data.rows()) / 2500);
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
  const std::string every = l.every > 1 ? " every " + std::to_string(l.every) : "";
  const auto line = [&](int col, const Text& title) {
    return data + every + " using 1:" + std::to_string(col + 1) + " with lines title " + title;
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
    figures.emplace_back(
        "actual_inputs.png",
        figure("actual_inputs.png", l.title + ": inputs acting on the plant", l.actual.size(),
               [&](std::ostream& g, std::size_t i) {
                 // What the plant's actual_inputs() returns (saturated, say),
                 // named as the trajectory's column is.
                 const PlotSeries& a = l.actual[i];
                 g << "set ylabel " << label(a, "actual_") << "\n"
                   << "plot " << line(a.column, str("actual_" + a.name));
                 const char* names[] = {"lower limit", "upper limit"};
                 int k = 0;
                 for (double limit : {l.limits[i].first, l.limits[i].second}) {
                   if (std::isfinite(limit)) {
                     g << ", " << limit << " with lines dt 2 lc 'gray' title "
                       << str(std::string(names[k]) + " " + format_number(limit, 4));
                   }
                   ++k;
                 }
                 g << "\n";
               }));
  }
  simple("states.png", l.title + ": states", l.states);
  if (!l.sliding.empty()) {
    figures.emplace_back("sliding.png",
                         figure("sliding.png", l.title + ": sliding variables", l.sliding.size(),
                                [&](std::ostream& g, std::size_t i) {
                                  g << "set ylabel " << label(l.sliding[i]) << "\n"
                                    << "plot " << line(l.sliding[i].column, str(l.sliding[i].name))
                                    << ", 0 with lines dt 3 lc 'black' title 's = 0'\n";
                                }));
  }
  if (!l.tracking.empty()) {
    figures.emplace_back(
        "tracking.png",
        figure("tracking.png", l.title + ": output and command", 2 * l.tracking.size(),
               [&](std::ostream& g, std::size_t i) {
                 const auto [out, ref] = l.tracking[i / 2];
                 const PlotSeries& s = l.tracking_outputs[i / 2];
                 g << "set ylabel "
                   << label(i % 2 == 0 ? s : PlotSeries{"error " + s.name, s.unit, 0}) << "\n";
                 if (i % 2 == 0) {
                   g << "plot " << line(out, str(s.name)) << ", " << line(ref, str("command"))
                     << "\n";
                 } else {
                   g << "plot " << data << every << " using 1:($" << out + 1 << "-$" << ref + 1
                     << ") with lines title " << str(s.name + " - command") << "\n";
                 }
               }));
  }

  const auto write_script = [&](const std::string& name, const std::string& text) {
    std::ofstream out(dir / name);
    out << text;
    if (!out) throw Error("cannot write the gnuplot script '" + (dir / name).string() + "'");
  };
  // One gnuplot for every figure first: a gnuplot start costs as much as a figure. Only when
  // it fails is each figure drawn on its own, so that the warning names every figure lost.
  std::string all;
  for (const auto& [file, script] : figures) all += script;
  write_script(".figures.gp", all);
  const GnuplotOutcome together =
      run_gnuplot(gnuplot, dir, {{".figures.gp", figures.back().first}}, std::chrono::seconds(60))
          .front();
  std::error_code removed;
  std::filesystem::remove(dir / ".figures.gp", removed);
  bool every_figure = together.ok;
  for (const auto& figure_file : figures) {
    every_figure = every_figure && std::filesystem::exists(dir / figure_file.first, removed);
  }
  std::vector<std::string> written;
  if (every_figure) {
    for (const auto& figure_file : figures) written.push_back(figure_file.first);
    return written;
  }
  std::vector<GnuplotJob> jobs;
  for (const auto& [file, script] : figures) {
    const std::string name = "." + file + ".gp";
    write_script(name, script);
    jobs.push_back({name, file});
  }
  const std::vector<GnuplotOutcome> outcomes =
      run_gnuplot(gnuplot, dir, jobs, std::chrono::seconds(60));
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
