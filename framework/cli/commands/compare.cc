// `smc compare GRID [--out DIR] [--force] [--threads N] [--json] [--set k=v]...`
// A thin layer over compose::prepare_compare / run_compare / write_compare (compose/compare_run.h).

#include <smc/cli/command.h>
#include <smc/cli/distributed.h>
#include <smc/cli/interrupt.h>
#include <iostream>

#include <smc/compose/compare_run.h>
#include <smc/compose/design_config.h>
#include <smc/output/output_dir.h>
#include <smc/output/progress.h>
#include <smc/report/compare_files.h>
#include <smc/report/compare_report.h>

namespace smc::cli::command {

namespace {
namespace compare_cmd {

struct Args {
  std::string grid;
  std::string out;
  bool force = false;
  bool json = false;
  std::size_t threads = 0;
  std::vector<std::string> sets;
  std::vector<std::string> unsets;
};

int run(const Args& args) {
  const std::unique_ptr<Cluster> ranks = join_cluster(args.threads);
  const Cluster& cluster = *ranks;
  const compose::CompareJob job = study::prepare_on_every_rank<compose::CompareJob>(
      cluster,
      [&] {
        const compose::Config config = compose::load_config(args.grid, args.sets, args.unsets);
        return compose::prepare_compare(config, PluginSearchPath::from_environment(), args.threads);
      },
      [](const compose::CompareJob& j) { return j.plugins; },
      [](const compose::CompareJob& j) { return j.config->toml_text(); });
  if (!cluster.leader()) {
    cluster.serve(compose::compare_task(job, nullptr));
    return kOk;
  }
  if (!args.out.empty()) output::check_output_dir(args.out, args.force);
  const std::size_t cells = job.variants.size() * job.setup.scenarios.size();
  output::Progress progress("compare", cells);
  study::CompareResult result;
  {
    const InterruptGuard guard;
    result = compose::run_compare(
        job, args.out.empty() ? study::CompareLog::kMetricsOnly : study::CompareLog::kTrajectory,
        [&](std::size_t done, std::size_t) { progress.update(done, 0.0, ""); }, &interrupted,
        &cluster.runner());
    progress.finish();
  }
  std::vector<std::string> notes;
  if (!args.out.empty()) notes = report::write_compare(args.out, true, job, result);
  for (const std::string& note : notes) std::cerr << "smc: warning: " << note << "\n";
  if (args.json) {
    std::cout << report::compare_json(job, result).dump(2) << "\n";
  } else {
    std::cout << report::compare_markdown(job, result);
    if (!args.out.empty()) {
      std::cout << "\nWritten to " << args.out
                << ": compare.md, compare.csv, compare.json, ranking.png, heatmap.png, "
                   "scenarios/<name>/ (tracking and commanded inputs of every variant)\n";
    }
  }
  std::cerr << "smc compare: " << cells << " flights in " << result.seconds << " s\n";
  if (!result.complete) {
    std::cerr << "smc: interrupted: the cells flown so far are written; the others are marked "
                 "not flown\n";
    return kInterrupted;
  }
  return kOk;
}

void options(CLI::App& app, Args& args) {
  app.add_option("grid", args.grid,
                 "TOML configuration with a [compare] section: axes of named variants, each a "
                 "set of overrides")
      ->required();
  app.add_option("-o,--out", args.out,
                 "Write compare.md, compare.csv, compare.json and the figures into this folder");
  app.add_flag("--force", args.force, "Replace a non-empty --out folder");
  app.add_flag("--json", args.json, "Print compare.json instead of the table");
  app.add_option("--threads", args.threads,
                 "Cells flown at once (per rank under mpirun; default: the CPUs this process may "
                 "use); the result is the same "
                 "for any count")
      ->check(CLI::Range(1, 1024));
  add_config_edits(app, args.sets, args.unsets);
}

}  // namespace compare_cmd
}  // namespace

const Command& compare_command() {
  static const Command command = make_command<compare_cmd::Args>(
      "compare",
      "Fly every variant of a grid (designers, reaching laws, smoothings) on every scenario "
      "and rank them",
      compare_cmd::options, compare_cmd::run, Ranks::kSpread);
  return command;
}

}  // namespace smc::cli::command
