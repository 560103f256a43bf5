// `smc plot RUN_DIR [RUN_DIR ...] [-o DIR] [--signals S ...] [--format png|svg|pdf] [--degrees]`:
// the figures of runs already written, redrawn, or several runs overlaid.

#include <smc/cli/command.h>
#include <iostream>

#include <smc/output/run_plot.h>

namespace smc::cli::command {

namespace {
namespace plot_cmd {

struct Args {
  std::vector<std::string> runs;
  std::string out;
  bool force = false;
  std::string format = "png";
  bool degrees = false;
  std::vector<std::string> signals;
  std::vector<std::string> labels;
  std::string title;
};

int run(const Args& args) {
  output::PlotRequest request;
  for (const std::string& r : args.runs) request.runs.emplace_back(r);
  request.out = args.out;
  request.force = args.force;
  request.format = args.format;
  request.degrees = args.degrees;
  request.signals = args.signals;
  request.labels = args.labels;
  request.title = args.title;
  std::string note;
  const std::vector<std::string> written = output::plot_runs(request, note);
  if (!note.empty()) std::cerr << "smc: warning: " << note << "\n";
  const std::string where = args.out.empty() ? args.runs.front() : args.out;
  for (const std::string& file : written) std::cout << "  " << where << "/" << file << "\n";
  return written.empty() ? kFailed : kOk;
}

void options(CLI::App& app, Args& args) {
  app.add_option("runs", args.runs,
                 "Run folders written by smc simulate --out (several are overlaid)")
      ->required();
  app.add_option("-o,--out", args.out,
                 "Write the figures into this folder (default: the run's own; needed for an "
                 "overlay)");
  app.add_flag("--force", args.force, "Replace a non-empty --out folder");
  app.add_option("--format", args.format, "png (default), svg or pdf");
  app.add_flag("--degrees", args.degrees, "Show angles (rad, rad/s) in degrees");
  app.add_option("--signals", args.signals,
                 "Only these trajectory columns, one panel each, e.g. --signals h,alpha,dE_cmd")
      ->allow_extra_args(false)
      ->delimiter(',');
  app.add_option("--title", args.title, "The figures' title (default: the run's)");
  app.add_option("--labels", args.labels, "Curve labels, one per run (default: folder names)")
      ->delimiter(',');
}

}  // namespace plot_cmd
}  // namespace

const Command& plot_command() {
  static const Command command = make_command<plot_cmd::Args>(
      "plot", "Redraw the figures of written runs, or overlay several runs", plot_cmd::options,
      plot_cmd::run);
  return command;
}

}  // namespace smc::cli::command
