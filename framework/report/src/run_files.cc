#include <smc/report/run_files.h>

#include <smc/output/plot_data.h>

#include <smc/base/format.h>

#include <smc/output/atomic_write.h>
#include <smc/output/plots.h>
#include <smc/report/run_report.h>

namespace smc::report {

using namespace smc::compose;
using namespace smc::output;

std::string trajectory_csv(const Trajectory& t) {
  std::string out;
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    if (c) out += ',';
    out += csv_field(t.columns[c]);
  }
  out += "\n";
  for (Eigen::Index r = 0; r < t.data.rows(); ++r) {
    for (Eigen::Index c = 0; c < t.data.cols(); ++c) {
      if (c) out += ',';
      append_round_trip(out, t.data(r, c));
    }
    out += '\n';
  }
  return out;
}

std::vector<std::string> write_run(const std::filesystem::path& stage, const SimulationJob& job,
                                   const SimulationResult& result, std::string& plot_note,
                                   bool degrees) {
  atomic_write(stage / "trajectory.csv", trajectory_csv(result.trajectory));
  std::vector<std::string> figures;
  if (result.trajectory.data.rows() > 1) {
    const std::string title = job.title.empty() ? job.plant.info.name : job.title;
    PlotLayout layout =
        plot_layout(result.trajectory, job.plant.info, job.references.size(), title);
    layout.final_window_start = result.metrics.final_window_start;
    if (degrees) show_degrees(layout);
    figures = render_plots(stage, result.trajectory, layout, plot_note);
  } else {
    plot_note = "the run stopped before a second instant was logged: no figures";
  }
  nlohmann::json summary = summary_json(job, result);
  summary["figures"] = figures;
  summary["figures_note"] = plot_note.empty() ? nlohmann::json() : nlohmann::json(plot_note);
  atomic_write(stage / "summary.json", summary.dump(2) + "\n");
  return figures;
}

}  // namespace smc::report
