#include <smc/report/compare_files.h>

#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/metric_paths.h>
#include <smc/core/metric_unit.h>
#include <algorithm>
#include <cmath>
#include <limits>

#include <smc/compose/compare_run.h>
#include <smc/output/atomic_write.h>
#include <smc/output/gnuplot.h>
#include <smc/output/output_dir.h>
#include <smc/output/palette.h>
#include <smc/output/plot_data.h>
#include <smc/output/plots.h>
#include <smc/report/compare_report.h>

namespace smc::report {

using namespace smc::compose;
using study::CompareLog;
using study::CompareRank;
using study::CompareResult;
using study::CompareRow;
using study::CompareTuning;
using study::row_metric;
using namespace smc::output;

namespace {

namespace fs = std::filesystem;

std::string number_text(double v) {
  if (!std::isfinite(v)) return "NaN";
  std::string out;
  append_round_trip(out, v);
  return out;
}

// Tics of `names` at 0, 1, ... as gnuplot literals.
std::string tics(const std::vector<std::string>& names) {
  std::string out = "(";
  for (std::size_t i = 0; i < names.size(); ++i) {
    out += (i ? ", " : "") + gnuplot_string(names[i], 80) + " " + std::to_string(i);
  }
  return out + ")";
}

std::string study_title(const CompareJob& job) {
  return "smc compare: " + (job.title.empty() ? job.config_source : job.title);
}

// ranking.csv and the bar chart of the ranking metric, best first at the top as in the
// table; failed variants have no bar and are named in the chart's note.
std::string ranking_figure(const fs::path& stage, const CompareJob& job, const CompareResult& r) {
  std::string csv = "rank,value\n";
  std::vector<std::string> names;
  for (std::size_t i = 0; i < r.ranking.size(); ++i) {
    const CompareRank& k = r.ranking[i];
    names.push_back(job.variants[k.variant].name);
    csv += std::to_string(i) + "," + number_text(k.worst ? *k.worst : NAN) + "\n";
  }
  atomic_write(stage / ".ranking.csv", csv);
  const double height = std::max(480.0, 22.0 * static_cast<double>(names.size()) + 160.0);
  const std::string scenarios =
      plural(static_cast<long long>(job.setup.scenarios.size()), "scenario");
  // An explicit range runs top to bottom as written: gnuplot's `reverse` only turns an
  // autoscaled axis.
  return "set terminal pngcairo noenhanced size 900," + std::to_string(static_cast<int>(height)) +
         " font 'Sans,9'\nset output 'ranking.png'\nset datafile separator ','\n"
         "set datafile columnheaders\nset grid x\nset style fill solid 0.7\nset key off\n"
         "set yrange [" +
         std::to_string(names.size()) + "-0.4:-0.6]\nset ytics " + tics(names) + "\nset xlabel " +
         gnuplot_string(metric_label(job.setup.rank_by, job.info) +
                        (job.setup.scenarios.size() > 1 ? " (worst scenario)" : "")) +
         "\nset xrange [0:*]\n" +
         gnuplot_canvas_title({study_title(job),
                               "ranking (lower is better; the variants that pass "
                               "every scenario first), the worst of " +
                                   scenarios + ", one flight each"},
                              900, 9) +
         "plot '.ranking.csv' using (0.5*$2):1:(0.5*$2):(0.35) with boxxyerror lc rgb "
         "'#1f77b4'\n";
}

// Each row's value of the ranking metric (none where it failed or did not complete), and the
// colour range of the heat map.
struct HeatScale {
  std::vector<std::optional<double>> values;
  bool any = false;  // Some row has a value.
  bool log = false;  // The range spans more than a factor 100: a log colour scale.
  double from = 0.0, to = 0.0;
};

HeatScale heat_scale(const CompareJob& job, const CompareResult& r) {
  HeatScale h;
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const CompareRow& row : r.rows) {
    std::optional<double> v;
    if (row.failure.empty() && row.result.completed()) {
      v = row_metric(row, job.setup.rank_by);
    }
    if (v && !std::isfinite(*v)) v.reset();
    if (v) {
      low = std::min(low, *v);
      high = std::max(high, *v);
    }
    h.values.push_back(v);
  }
  h.any = std::isfinite(low);
  h.log = h.any && low > 0.0 && high / low > 100.0;
  // The colour range, set rather than autoscaled (gnuplot would round it out to tics), so
  // that each cell's colour, and its text's, is known here.
  h.from = low;
  h.to = high;
  if (h.any && !(high > low)) {
    const double pad = low != 0.0 ? 0.05 * std::abs(low) : 1.0;
    h.from = low - pad;
    h.to = high + pad;
  }
  return h;
}

// heatmap.csv: per row its cell, value and the colour of its text.
std::string heat_csv(const CompareResult& r, const HeatScale& h) {
  const double from = h.from, to = h.to;
  const Palette palette{{0.0, 0xffffcc}, {0.5, 0xfd8d3c}, {1.0, 0x800026}};
  std::string csv = "scenario,variant,value,text\n";
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const std::optional<double>& v = h.values[i];
    Rgb text = 0x000000;
    if (v) {
      const double f =
          h.log ? std::log(*v / from) / std::log(to / from) : (*v - from) / (to - from);
      text = text_colour_on(palette_colour(palette, f));
    }
    csv += std::to_string(r.rows[i].scenario) + "," + std::to_string(r.rows[i].variant) + "," +
           number_text(v ? *v : NAN) + "," + std::to_string(text) + "\n";
  }
  return csv;
}

// heatmap.csv and the variant × scenario map of the ranking metric, variants top down in
// the order of the grid, each value printed in black or white, whichever reads on its cell.
std::string heat_figure(const fs::path& stage, const CompareJob& job, const CompareResult& r) {
  const std::size_t scenarios = job.setup.scenarios.size();
  const HeatScale h = heat_scale(job, r);
  atomic_write(stage / ".heatmap.csv", heat_csv(r, h));
  std::vector<std::string> variants, names;
  for (const CompareVariant& v : job.variants) variants.push_back(v.name);
  for (const CompareChoice& s : job.setup.scenarios) names.push_back(s.name);
  const double height = std::max(480.0, 22.0 * static_cast<double>(variants.size()) + 160.0);
  const std::size_t width = 560 + 110 * scenarios;
  std::string g = "set terminal pngcairo noenhanced size " + std::to_string(width) + "," +
                  std::to_string(static_cast<int>(height)) +
                  " font 'Sans,9'\nset output 'heatmap.png'\nset datafile separator ','\n"
                  "set datafile columnheaders\nset key off\nset xtics " +
                  tics(names) + "\nset ytics " + tics(variants) +
                  "\nset xrange [-0.5:" + std::to_string(scenarios) + "-0.5]\nset yrange [" +
                  std::to_string(variants.size()) +
                  "-0.5:-0.5]\nset palette defined (0 '#ffffcc', 0.5 '#fd8d3c', 1 '#800026')\n"
                  "set format cb '%.3g'\nset rmargin 12\nset cblabel " +
                  gnuplot_string(metric_label(job.setup.rank_by, job.info)) + "\n" +
                  gnuplot_canvas_title({study_title(job),
                                        "variant x scenario, one flight per cell (blank: "
                                        "failed or did not complete)"},
                                       width, 9);
  if (h.log) g += "set logscale cb\n";
  if (h.any) g += "set cbrange [" + number_text(h.from) + ":" + number_text(h.to) + "]\n";
  g += "plot '.heatmap.csv' using 1:2:3 with image, '' using 1:2:(sprintf('%.3g', $3)):4 with "
       "labels tc rgb variable font 'Sans,8'\n";
  return g;
}

// Per scenario: the tracked output and the commanded inputs of every flown variant, overlaid.
std::vector<std::string> overlays(const fs::path& stage, const CompareJob& job,
                                  const CompareResult& r) {
  std::vector<std::string> notes;
  const std::size_t scenarios = job.setup.scenarios.size();
  for (std::size_t k = 0; k < scenarios; ++k) {
    const std::string& name = job.setup.scenarios[k].name;
    const fs::path folder = stage / "scenarios" / name;
    fs::create_directories(folder);
    std::vector<PlotSource> sources;
    std::optional<PlotLayout> layout;
    for (std::size_t v = 0; v < job.variants.size(); ++v) {
      const CompareRow& row = r.rows[v * scenarios + k];
      if (!row.failure.empty() || row.result.trajectory.data.rows() == 0) continue;
      if (!layout) {
        layout =
            plot_layout(row.result.trajectory, job.info, job.tracked.size(),
                        (job.title.empty() ? job.config_source : job.title) + ", scenario " + name);
        layout->states.clear();
        layout->sliding.clear();
        layout->actual.clear();
        layout->final_window_start = row.result.metrics.final_window_start;
      }
      const std::string file = ".v" + std::to_string(v) + ".bin";
      const PlotData rows = plot_rows(
          PlotData{row.result.trajectory.columns, row.result.trajectory.data}, layout->tracking);
      write_plot_file(folder / file, rows);
      sources.push_back({file, job.variants[v].name, rows.columns.size()});
    }
    if (!layout) {
      notes.push_back("scenario '" + name + "': no variant flew, so no overlay was drawn");
      continue;
    }
    std::string note;
    (void)render_plots(folder, sources, *layout, "png", note);
    for (const PlotSource& s : sources) fs::remove(folder / s.file);
    if (!note.empty()) notes.push_back("scenario '" + name + "': " + note);
  }
  return notes;
}

}  // namespace

FigureSet compare_figure_scripts(const fs::path& stage, const CompareJob& job,
                                 const CompareResult& r) {
  FigureSet out;
  out.scripts = {{"ranking.png", ranking_figure(stage, job, r)},
                 {"heatmap.png", heat_figure(stage, job, r)}};
  out.data = {".ranking.csv", ".heatmap.csv"};
  return out;
}

std::vector<std::string> write_compare(const fs::path& dir, bool force, const CompareJob& job,
                                       const CompareResult& r) {
  check_output_dir(dir, force);
  std::vector<std::string> notes;
  write_staged(dir, [&](const fs::path& stage) {
    atomic_write(stage / "compare.md", compare_markdown(job, r));
    atomic_write(stage / "compare.csv", compare_csv(job, r));
    atomic_write(stage / "compare.json", compare_json(job, r).dump(2) + "\n");
    const FigureSet figures = compare_figure_scripts(stage, job, r);
    for (std::string& n : draw_figures(stage, figures.scripts)) notes.push_back(std::move(n));
    for (const std::string& f : figures.data) fs::remove(stage / f);
    if (!find_gnuplot().empty()) {
      for (std::string& n : overlays(stage, job, r)) notes.push_back(std::move(n));
    }
  });
  return notes;
}

}  // namespace smc::report
