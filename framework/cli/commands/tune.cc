// `smc tune [CONFIG] [--out DIR] [--force] [--json] [--threads N] [--seed S] [--set k=v]...`
// A thin layer over compose::prepare_tune / run_tune / write_tuning (compose/tune_run.h).

#include <smc/base/format.h>
#include <smc/cli/command.h>
#include <smc/cli/distributed.h>
#include <smc/cli/interrupt.h>
#include <unistd.h>
#include <iostream>

#include <smc/compose/design_config.h>
#include <smc/compose/tune_run.h>
#include <smc/compose/tune_worst.h>
#include <smc/output/output_dir.h>
#include <smc/output/progress.h>
#include <smc/report/tune_checks.h>
#include <smc/report/tune_files.h>
#include <smc/report/tune_pareto.h>
#include <smc/report/tune_report.h>
#include <smc/report/tuned_toml.h>

namespace smc::cli::command {

namespace {
namespace tune_cmd {

struct Args {
  std::string config;
  std::string out;
  bool force = false;
  bool json = false;
  std::size_t threads = 0;
  long long seed = -1;
  int pareto = 0;
  std::vector<std::string> sets;
  std::vector<std::string> unsets;
};

compose::TuneJob prepare(const Args& args, const Cluster& cluster) {
  return study::prepare_on_every_rank<compose::TuneJob>(
      cluster,
      [&] {
        const compose::Config config = compose::load_config(args.config, args.sets, args.unsets);
        return compose::prepare_tune(
            config, PluginSearchPath::from_environment(),
            args.seed >= 0 ? std::optional<std::uint64_t>(static_cast<std::uint64_t>(args.seed))
                           : std::nullopt,
            args.threads);
      },
      [](const compose::TuneJob& j) { return j.plugins; },
      [](const compose::TuneJob& j) {
        return j.config->toml_text() + "\n" + std::to_string(j.setup.spec.optimizer.seed);
      });
}

// What the search found: the tuning, and the Pareto sweep and worst-case search when asked.
struct Found {
  study::TuneResult result;
  std::optional<report::ParetoSweep> sweep;
  compose::WorstCaseSearch worst;
  bool worst_case = false;
};

// Shows the best so far on the progress line, and each new best on its own line when stderr
// is not a terminal.
study::TuneObserver progress_observer(output::Progress& progress, int& last_best) {
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  return [&progress, &last_best, terminal](const study::HistoryEntry& e,
                                           const study::HistoryEntry& best) {
    // Until a feasible point is found the best is the least violating, whatever its objective.
    const std::string label =
        "best " + format_number(best.value.objective, 4) +
        (best.feasible ? " feasible" : " infeasible by " + format_number(best.violation, 3));
    progress.update(static_cast<std::size_t>(e.evaluation), 0.0, label);
    if (!terminal && best.evaluation != last_best) {
      last_best = best.evaluation;
      std::cerr << "smc tune: evaluation " << e.evaluation << " (" << study::to_string(e.stage)
                << "): " << label << "\n";
    }
  };
}

// Tunes (against the worst case when [tune.worst_case] is given), then traces the Pareto
// front when asked, until done or interrupted.
void search(compose::TuneJob& job, const Args& args, const Cluster& cluster, Found& found) {
  const study::OptimizerOptions& o = job.setup.spec.optimizer;
  const std::size_t budget =
      static_cast<std::size_t>(1 + (o.global == "none" ? 0 : o.global_evaluations) +
                               (o.local == "none" ? 0 : o.local_evaluations));
  output::Progress progress("tune", budget);
  int last_best = 0;
  const study::TuneObserver observer = progress_observer(progress, last_best);
  found.worst_case = !job.setup.worst_case.box.empty();
  const InterruptGuard guard;
  found.result = found.worst_case
                     ? compose::tune_worst_case(job, found.worst, observer, &interrupted)
                     : compose::run_tune(job, observer, &interrupted, &cluster.runner());
  progress.finish();
  if (args.pareto > 0 && !interrupted) {
    std::cerr << "smc tune: tracing the trade-off with " << args.pareto << " more tunings\n";
    found.sweep = report::pareto_sweep(job, found.result, args.pareto, &interrupted);
  }
}

void print_tuning(const compose::TuneJob& job, const study::TuneResult& result,
                  const report::TuneExtras& extras, const Args& args) {
  if (args.json) {
    std::cout << report::tuning_json(job, result, extras).dump(2) << "\n";
    return;
  }
  std::cout << report::tuning_report(job, result, extras);
  if (!args.out.empty()) {
    std::cout << "\nWritten to " << args.out << ": tuned.toml (fly it with `smc simulate "
              << args.out << "/tuned.toml`), tuning.json, report.md, convergence.png, "
              << (extras.pareto != nullptr ? "pareto.csv, pareto.png, " : "") << "scenarios/\n";
  }
}

int run(const Args& args) {
  const std::unique_ptr<Cluster> ranks = join_cluster(args.threads);
  const Cluster& cluster = *ranks;
  compose::TuneJob job = prepare(args, cluster);
  if (!cluster.leader()) {
    cluster.serve(compose::tune_task(job));
    return kOk;
  }
  if (!args.out.empty()) output::check_output_dir(args.out, args.force);
  if (args.pareto > 0) (void)report::pareto_constraint(job);  // Before the long search.
  Found found;
  search(job, args, cluster, found);
  const study::TuneResult& result = found.result;
  const report::TuneExtras extras{found.sweep ? &*found.sweep : nullptr,
                                  found.worst_case ? &found.worst : nullptr};

  std::vector<std::string> notes;
  if (!args.out.empty()) notes = report::write_tuning(args.out, true, job, result, extras);
  for (const std::string& note : notes) std::cerr << "smc: warning: " << note << "\n";
  print_tuning(job, result, extras, args);
  // The findings the report holds that must not be missed, on stderr too.
  for (const std::string& w : report::tuning_warnings(job, result)) {
    std::cerr << "smc: warning: " << w << "\n";
  }
  if (interrupted) {
    std::cerr << "smc: interrupted: the best point after " << result.evaluations
              << " evaluations is written, marked incomplete\n";
    return kInterrupted;
  }
  if (!result.best.feasible) {
    std::cerr << "smc: " << compose::tuning_verdict(job, result) << "\n";
    return kNotPassed;
  }
  return kOk;
}

void options(CLI::App& app, Args& args) {
  app.add_option("config", args.config,
                 "TOML configuration with a [tune] section (omit for the embedded aircraft "
                 "example 2, which has none)");
  app.add_option("-o,--out", args.out,
                 "Write tuned.toml, tuning.json, report.md, convergence.png and scenarios/ "
                 "into this folder");
  app.add_flag("--force", args.force, "Replace a non-empty --out folder");
  app.add_flag("--json", args.json, "Print tuning.json instead of the report");
  app.add_option("--threads", args.threads,
                 "Scenarios flown at once (per rank under mpirun; default: the CPUs this process "
                 "may use); the result is the "
                 "same for any count")
      ->check(CLI::Range(1, 1024));
  app.add_option("--pareto", args.pareto,
                 "Then trace the trade-off between the objective and the tracking-error bound: "
                 "K more tunings with the bound from 0.5 to 1.5 times its value (pareto.csv, "
                 "pareto.png)")
      ->check(CLI::Range(2, 100));
  app.add_option("--seed", args.seed, "NLopt's seed (default: [tune] seed, or 1)")
      ->check(CLI::Range(0LL, 4294967295LL));
  add_config_edits(app, args.sets, args.unsets);
}

}  // namespace tune_cmd
}  // namespace

const Command& tune_command() {
  static const Command command = make_command<tune_cmd::Args>(
      "tune",
      "Tune gains (rho, delta, any numeric key) with NLopt against chatter, subject to "
      "[requirements] on every scenario",
      tune_cmd::options, tune_cmd::run, Ranks::kSpread);
  return command;
}

}  // namespace smc::cli::command
