// `smc montecarlo CONFIG [--samples N] [--seed S] [--out DIR] [--threads N] [--resume] ...`
// A thin layer over compose::prepare_montecarlo / run_montecarlo (compose/montecarlo_run.h).

#include <smc/cli/command.h>
#include <smc/cli/distributed.h>
#include <smc/cli/interrupt.h>
#include <filesystem>
#include <iostream>

#include <smc/compose/design_config.h>
#include <smc/compose/montecarlo_run.h>
#include <smc/output/output_dir.h>
#include <smc/output/progress.h>
#include <smc/report/montecarlo_files.h>
#include <smc/report/montecarlo_report.h>
#include <smc/report/samples_csv.h>
#include <smc/study/montecarlo_statistics.h>

namespace smc::cli::command {

namespace {
namespace montecarlo_cmd {

struct Args {
  std::string config;
  std::string out;
  bool force = false;
  bool resume = false;
  bool json = false;
  long long samples = -1;
  long long seed = -1;
  std::size_t threads = 0;
  std::vector<std::string> sets;
  std::vector<std::string> unsets;
};

compose::MonteCarloJob prepare(const Args& args, const Cluster& cluster) {
  return study::prepare_on_every_rank<compose::MonteCarloJob>(
      cluster,
      [&] {
        const compose::Config config = compose::load_config(args.config, args.sets, args.unsets);
        return compose::prepare_montecarlo(
            config, PluginSearchPath::from_environment(),
            args.samples >= 0 ? std::optional<std::size_t>(static_cast<std::size_t>(args.samples))
                              : std::nullopt,
            args.seed >= 0 ? std::optional<std::uint64_t>(static_cast<std::uint64_t>(args.seed))
                           : std::nullopt,
            args.threads);
      },
      compose::plugin_files,
      [](const compose::MonteCarloJob& j) {
        return j.config->toml_text() + "\n" + std::to_string(j.setup.plan.samples) + " " +
               std::to_string(j.setup.plan.seed);
      });
}

// How many samples the --out folder holds already, when it can be read.
void say_resuming(const compose::MonteCarloJob& job, const Args& args) {
  try {
    const std::size_t held =
        report::read_samples(job, std::filesystem::path(args.out) / "samples.csv").size();
    std::cerr << "smc: resuming " << args.out << ": samples.csv holds " << held << " of "
              << job.spec.sampler->size() << " samples; flying the "
              << job.spec.sampler->size() - held << " missing\n";
  } catch (const Error&) {
    // run_montecarlo() says what is wrong with the folder.
  }
}

// Flies the samples (into --out when given) until done or interrupted; whether all were flown.
bool fly(const compose::MonteCarloJob& job, const Args& args, const Cluster& cluster,
         std::vector<study::SampleRecord>& records, std::vector<std::string>& notes) {
  output::Progress progress("montecarlo", job.spec.sampler->size());
  const auto on_progress = [&](std::size_t done, std::size_t) { progress.update(done, 0.0, ""); };
  bool complete = false;
  const InterruptGuard guard;
  if (args.out.empty()) {
    complete = study::run_samples(
        job.spec, records,
        [&](const std::vector<study::SampleRecord>& done, std::size_t) {
          on_progress(done.size(), job.spec.sampler->size());
        },
        &interrupted, &cluster.runner());
  } else {
    records = report::run_montecarlo(job, args.out, args.force, args.resume, notes, on_progress,
                                     &interrupted, &cluster.runner());
    complete = records.size() == job.spec.sampler->size();
  }
  progress.finish();
  return complete;
}

void print_report(const compose::MonteCarloJob& job,
                  const std::vector<study::SampleRecord>& records, const Args& args,
                  bool complete) {
  const study::MonteCarloStatistics report = study::montecarlo_statistics(job.spec, records);
  if (args.json) {
    std::cout << report::montecarlo_json(job, records, report).dump(2) << "\n";
    return;
  }
  std::cout << report::montecarlo_markdown(job, records, report);
  if (!args.out.empty() && complete) {
    std::string written;
    for (const char* file : {"samples.csv", "report.md", "montecarlo.json", "histograms.png",
                             "scatter.png", "run.json"}) {
      if (!std::filesystem::exists(std::filesystem::path(args.out) / file)) continue;
      written += (written.empty() ? "" : ", ") + std::string(file);
    }
    std::cout << "\nWritten to " << args.out << ": " << written << "\n";
  }
}

int run(const Args& args) {
  if (args.resume && args.out.empty()) {
    throw Error("--resume continues the run in an --out folder: give --out DIR");
  }
  if (args.resume && args.force) {
    throw Error("--resume keeps the folder's samples and --force would replace them: give one");
  }
  const std::unique_ptr<Cluster> ranks = join_cluster(args.threads);
  const Cluster& cluster = *ranks;
  const compose::MonteCarloJob job = prepare(args, cluster);
  if (!cluster.leader()) {
    cluster.serve(study::sample_task(job.spec));
    return kOk;
  }
  if (args.resume) say_resuming(job, args);
  std::vector<study::SampleRecord> records;
  std::vector<std::string> notes;
  const bool complete = fly(job, args, cluster, records, notes);
  for (const std::string& note : notes) std::cerr << "smc: warning: " << note << "\n";
  print_report(job, records, args, complete);
  if (!complete) {
    std::cerr << "smc: interrupted after " << records.size() << " of " << job.spec.sampler->size()
              << " samples"
              << (args.out.empty() ? std::string()
                                   : "; samples.csv keeps them: continue with the same command "
                                     "and --resume")
              << "\n";
    return kInterrupted;
  }
  return kOk;
}

void options(CLI::App& app, Args& args) {
  app.add_option("config", args.config,
                 "TOML configuration with a [montecarlo] section: distributions over numeric "
                 "keys")
      ->required();
  app.add_option("-n,--samples", args.samples, "Samples to fly (default: [montecarlo] samples)")
      ->check(CLI::Range(1LL, 1000000000LL));
  app.add_option("--seed", args.seed, "The seed of every draw (default: [montecarlo] seed, or 1)")
      ->check(CLI::Range(0LL, 9007199254740992LL));
  app.add_option("-o,--out", args.out,
                 "Stream samples.csv into this folder, then write report.md, montecarlo.json "
                 "and the figures");
  app.add_flag("--force", args.force, "Replace a non-empty --out folder");
  app.add_flag("--resume", args.resume,
               "Continue an interrupted run in --out (the same configuration and options)");
  app.add_flag("--json", args.json, "Print montecarlo.json instead of the report");
  app.add_option("--threads", args.threads,
                 "Samples flown at once (per rank under mpirun; default: the CPUs this process may "
                 "use); the result is the "
                 "same for any count")
      ->check(CLI::Range(1, 1024));
  add_config_edits(app, args.sets, args.unsets);
}

}  // namespace montecarlo_cmd
}  // namespace

const Command& montecarlo_command() {
  static const Command command = make_command<montecarlo_cmd::Args>(
      "montecarlo",
      "Fly the configured controller on many sampled plants or gains and report how robust it "
      "is",
      montecarlo_cmd::options, montecarlo_cmd::run, Ranks::kSpread);
  return command;
}

}  // namespace smc::cli::command
