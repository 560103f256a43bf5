#include <smc/compose/plots.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

#include <smc/compose/gnuplot.h>
#include <smc/compose/plot_data.h>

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

// A figure's title in lines of at most about 95 characters per 640 px column at 9 pt: broken
// after its last ": " (what the figure shows goes on its own line), then at spaces.
Text title_text(const std::string& title, std::size_t cols) {
  const std::size_t width = 95 * cols;
  if (title.size() <= width) return str(title);
  std::vector<std::string> lines;
  const std::size_t colon = title.rfind(": ");
  std::string head = colon == std::string::npos ? title : title.substr(0, colon + 1);
  while (head.size() > width) {
    std::size_t cut = head.rfind(' ', width);
    if (cut == std::string::npos || cut == 0) cut = width;
    lines.push_back(head.substr(0, cut));
    head = head.substr(cut + (head[cut] == ' ' ? 1 : 0));
  }
  lines.push_back(head);
  if (colon != std::string::npos) lines.push_back(title.substr(colon + 2));
  // One gnuplot string, lines joined by "\n" inside it.
  Text out = "\"";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const Text line = str(lines[i]);
    out += (i ? "\\n" : "") + line.substr(1, line.size() - 2);
  }
  return out + "\"";
}

// The terminal line of a figure of `cols` × `rows` panels in `format`.
std::string terminal(const std::string& format, std::size_t cols, std::size_t rows,
                     std::size_t legend = 0, std::size_t legend_rows = 0) {
  // A legend column of `legend_rows` entries (about 11 px each) beside the first panel sets
  // the least height of a panel.
  const std::size_t w = 640 * cols + legend,
                    h = std::max<std::size_t>({260 * rows, 360, (11 * legend_rows + 80) * rows});
  std::ostringstream t;
  // noenhanced: names are printed literally (no subscripts from '_', no '@' or '{}' markup).
  if (format == "svg") {
    t << "set terminal svg noenhanced size " << w << "," << h << " font 'Sans,9'\n";
  } else if (format == "pdf") {
    t << "set terminal pdfcairo noenhanced size " << format_number(w / 96.0, 4) << "in,"
      << format_number(h / 96.0, 4) << "in font 'Sans,7'\n";
  } else {
    t << "set terminal pngcairo noenhanced size " << w << "," << h << " font 'Sans,9'\n";
  }
  return t.str();
}

// The script of one figure with a panel per series; `panel` writes each panel's commands.
// Width of the legend column of an overlay of many runs, in pixels.
constexpr std::size_t kLegendWidth = 380;

std::string figure(const std::string& file, const std::string& format, const std::string& title,
                   std::size_t panels, const std::function<void(std::ostream&, std::size_t)>& panel,
                   std::size_t legend_rows = 0) {
  std::ostringstream g;
  const std::size_t cols = panels > 4 ? 2 : 1;
  const std::size_t rows = (panels + cols - 1) / cols;
  // legend_rows > 0: an overlay of many runs, with one legend column of that many entries.
  const bool many = legend_rows > 0;
  const std::size_t legend = many ? kLegendWidth : 0;
  g << terminal(format, cols, rows, legend, legend_rows) << "set output " << str(file) << "\n";
  if (many) {
    // One legend for the figure, in a column right of the panels, which keep one width.
    const double edge = static_cast<double>(640 * cols) / static_cast<double>(640 * cols + legend);
    g << "set rmargin at screen " << format_number(edge - 0.01, 4) << "\nset key at screen "
      << format_number(edge + 0.01, 4)
      << ", screen 0.92 left top vertical Left reverse font ',7' samplen 2 spacing 0.85 maxrows "
         "200\n";
  } else {
    // The legend sits in the top margin, off the data.
    g << "set key tmargin right horizontal\n";
  }
  g << "set grid\n"
    // 5% headroom, so that a curve at its extreme is not hidden by the border. Each value
    // needs its own `graph`: gnuplot 5.4 reads bare ones in first-axis units.
    << "set offsets graph 0, graph 0, graph 0.05, graph 0.05\n"
    << "set autoscale xfixmin\nset autoscale xfixmax\nset xlabel 't [s]'\n"
    << "set multiplot layout " << rows << "," << cols << " title " << title_text(title, cols)
    << "\n";
  for (std::size_t i = 0; i < panels; ++i) {
    if (many && i == 1) g << "unset key\n";
    panel(g, i);
  }
  g << "unset multiplot\nset output\n";
  return g.str();
}

// Draws `figures` (file, script) in `dir`: all in one gnuplot, else one per figure.
std::vector<std::string> draw(const std::filesystem::path& gnuplot,
                              const std::filesystem::path& dir,
                              const std::vector<FigureScript>& figures, std::string& note) {
  if (figures.empty()) return {};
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
    note += " (the data in trajectory.csv and summary.json are complete)";
  }
  return written;
}

}  // namespace

PlotLayout plot_layout(const std::vector<std::string>& columns, const PlantInfo& info,
                       std::size_t refs, const std::string& title) {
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
  const int sliding = static_cast<int>(columns.size()) - c - static_cast<int>(refs) -
                      static_cast<int>(info.input_names.size());
  for (int i = 0; i < sliding; ++i) {
    l.sliding.push_back({columns[static_cast<std::size_t>(c)], "", c});
    ++c;
  }
  for (std::size_t r = 0; r < refs; ++r) {
    const std::string out = columns[static_cast<std::size_t>(c)].substr(4);  // "ref_<state>".
    for (const PlotSeries& s : l.states) {
      if (s.name == out) {
        l.tracking.emplace_back(s.column, c);
        l.tracking_outputs.push_back(s);
      }
    }
    ++c;
  }
  for (std::size_t k = 0; k < l.tracking.size(); ++k) {
    l.error_columns.push_back(static_cast<int>(columns.size() + k));
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < info.input_names.size(); ++j) {
    l.actual.push_back({info.input_names[j], unit(info.input_units, j), c++});
    l.limits.emplace_back(info.input_min.empty() ? -inf : info.input_min[j],
                          info.input_max.empty() ? inf : info.input_max[j]);
  }
  return l;
}

PlotLayout plot_layout(const Trajectory& t, const PlantInfo& info, std::size_t refs,
                       const std::string& title) {
  return plot_layout(t.columns, info, refs, title);
}

void show_degrees(PlotLayout& l) {
  const double deg = 180.0 / std::numbers::pi;
  const auto convert = [&](PlotSeries& s) {
    if (s.unit == "rad")
      s.unit = "deg";
    else if (s.unit == "rad/s")
      s.unit = "deg/s";
    else
      return false;
    s.scale *= deg;
    return true;
  };
  for (auto* group : {&l.states, &l.inputs, &l.tracking_outputs, &l.signals}) {
    for (PlotSeries& s : *group) convert(s);
  }
  for (std::size_t j = 0; j < l.actual.size(); ++j) {
    if (convert(l.actual[j])) l.limits[j] = {l.limits[j].first * deg, l.limits[j].second * deg};
  }
}

void select_signals(PlotLayout& l, const std::vector<std::string>& columns,
                    const std::vector<std::string>& names, const PlantInfo& info) {
  l.signals.clear();
  for (const std::string& name : names) {
    const std::optional<std::size_t> c = position_of(columns, name);
    if (!c || *c == 0) {
      std::vector<std::string> signals(columns.begin() + 1, columns.end());
      throw Error("--signals: no signal '" + name + "' in trajectory.csv" +
                  did_you_mean(name, signals) + "; the signals are: " + join(signals));
    }
    std::string unit;
    const std::string base = name.rfind("ref_", 0) == 0      ? name.substr(4)
                             : name.rfind("actual_", 0) == 0 ? name.substr(7)
                                                             : name;
    if (const auto i = position_of(info.state_names, base); i && *i < info.state_units.size()) {
      unit = info.state_units[*i];
    } else if (const auto j = position_of(info.input_names, base);
               j && *j < info.input_units.size()) {
      unit = info.input_units[*j];
    }
    l.signals.push_back({name, unit, static_cast<int>(*c)});
  }
}

void check_plot_format(const std::string& format) {
  if (format != "png" && format != "svg" && format != "pdf") {
    throw Error("--format '" + format + "': give png, svg or pdf");
  }
}

std::vector<std::string> render_plots(const std::filesystem::path& dir,
                                      const Trajectory& trajectory, const PlotLayout& layout,
                                      std::string& note) {
  const std::string file = ".figures.bin";
  const PlotData rows = plot_rows({trajectory.columns, trajectory.data}, layout.tracking);
  write_plot_file(dir / file, rows);
  std::vector<std::string> written =
      render_plots(dir, {{file, "", rows.columns.size()}}, layout, "png", note);
  std::error_code ec;
  std::filesystem::remove(dir / file, ec);
  return written;
}

std::vector<std::string> render_plots(const std::filesystem::path& dir,
                                      const std::vector<PlotSource>& sources, const PlotLayout& l,
                                      const std::string& format, std::string& note) {
  check_plot_format(format);
  const std::filesystem::path gnuplot = find_gnuplot();
  if (gnuplot.empty()) {
    note = "gnuplot is not on PATH: no figures were drawn (scripts/setup.sh installs it)";
    return {};
  }
  return draw(gnuplot, dir, figure_scripts(sources, l, format), note);
}

std::vector<FigureScript> figure_scripts(const std::vector<PlotSource>& sources,
                                         const PlotLayout& l, const std::string& format) {
  check_plot_format(format);
  // Many runs share one legend beside the panels, each curve named by its run alone.
  const bool many = sources.size() > 4;
  const std::size_t legend_rows = many ? sources.size() + 1 : 0;
  // One curve per source; `expr` is the plotted expression of a row ("$3", "($3-$5)").
  const auto curves = [&](const std::string& expr, const std::string& title, bool first_only) {
    std::string out;
    for (std::size_t k = 0; k < sources.size(); ++k) {
      const PlotSource& src = sources[k];
      if (!out.empty()) out += ", ";
      // Every row of the plot file is drawn: plot_rows() already reduced it to a min/max
      // envelope (gnuplot's `every k` would alias a chattering input into a smooth curve).
      out += str(src.file) + " " + plot_file_format(src.columns) + " using 1:" + expr +
             " with lines title " +
             str(src.label.empty() || first_only ? title
                 : many                          ? src.label
                                                 : src.label + ": " + title);
      // Eight colours, then the same with dashes: many curves stay apart.
      if (many) {
        out += first_only
                   ? std::string(" lc rgb 'black' lw 2")
                   : " lc " + std::to_string(k % 8 + 1) + " dt " + std::to_string(k / 8 % 5 + 1);
      }
      if (first_only) break;
    }
    return out;
  };
  const auto column = [](const PlotSeries& s) {
    const std::string c = "$" + std::to_string(s.column + 1);
    return s.scale == 1.0 ? "(" + c + ")" : "(" + format_number(s.scale, 17) + "*" + c + ")";
  };
  const auto line = [&](const PlotSeries& s, const std::string& title) {
    return curves(column(s), title, false);
  };
  const auto file = [&](const std::string& stem) { return stem + "." + format; };
  std::vector<FigureScript> figures;
  const auto simple = [&](const std::string& stem, const std::string& title,
                          const std::vector<PlotSeries>& series) {
    if (series.empty()) return;
    figures.emplace_back(file(stem), figure(
                                         file(stem), format, title, series.size(),
                                         [&](std::ostream& g, auto i) {
                                           g << "set ylabel " << label(series[i]) << "\n"
                                             << "plot " << line(series[i], series[i].name) << "\n";
                                         },
                                         legend_rows));
  };
  if (!l.signals.empty()) {
    simple("signals", l.title + ": " + std::to_string(l.signals.size()) + " signals", l.signals);
    return figures;
  }
  simple("commanded_inputs", l.title + ": commanded inputs", l.inputs);
  if (!l.actual.empty()) {
    figures.emplace_back(file("actual_inputs"),
                         figure(
                             file("actual_inputs"), format,
                             l.title + ": inputs acting on the plant", l.actual.size(),
                             [&](std::ostream& g, std::size_t i) {
                               // What the plant's actual_inputs() returns (saturated, say),
                               // named as the trajectory's column is.
                               const PlotSeries& a = l.actual[i];
                               g << "set ylabel " << label(a, "actual_") << "\n"
                                 << "plot " << line(a, "actual_" + a.name);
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
                             },
                             legend_rows));
  }
  simple("states", l.title + ": states", l.states);
  if (!l.sliding.empty()) {
    figures.emplace_back(file("sliding"), figure(
                                              file("sliding"), format,
                                              l.title + ": sliding variables", l.sliding.size(),
                                              [&](std::ostream& g, std::size_t i) {
                                                g << "set ylabel " << label(l.sliding[i]) << "\n"
                                                  << "plot "
                                                  << line(l.sliding[i], l.sliding[i].name)
                                                  << ", 0 with lines dt 3 lc 'black' title "
                                                  << str("s = 0") << "\n";
                                              },
                                              legend_rows));
  }
  if (!l.tracking.empty()) {
    figures.emplace_back(
        file("tracking"),
        figure(
            file("tracking"), format, l.title + ": output and command", 2 * l.tracking.size(),
            [&](std::ostream& g, std::size_t i) {
              const PlotSeries& s = l.tracking_outputs[i / 2];
              PlotSeries command = s, error = s;
              command.column = l.tracking[i / 2].second;
              error.column = l.error_columns[i / 2];
              g << "set ylabel " << label(i % 2 == 0 ? s : PlotSeries{"error " + s.name, s.unit, 0})
                << "\n";
              if (i % 2 == 0) {
                // The command once: every run of an overlay follows the same one.
                g << "plot " << line(s, s.name) << ", " << curves(column(command), "command", true)
                  << "\n";
              } else {
                g << "plot " << curves(column(error), s.name + " - command", false) << "\n";
              }
            },
            legend_rows));
  }
  return figures;
}

}  // namespace smc::compose
