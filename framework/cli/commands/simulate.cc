// `smc simulate [CONFIG...] [--out DIR] [--force] [--json] [--set key=value]...`
// The batch policy (check all first, one folder per run, failures do not stop the others) is
// compose's (compose/batch.h).

#include <smc/base/error.h>
#include <smc/cli/command.h>
#include <smc/compose/codegen_job.h>
#include <iostream>
#include <nlohmann/json.hpp>

#include <smc/report/batch.h>
#include <smc/report/run_report.h>

namespace smc::cli::command {

namespace {
namespace simulate_cmd {

struct Args {
  std::vector<std::string> configs;
  std::string out;
  bool force = false;
  bool degrees = false;
  bool json = false;
  std::vector<std::string> sets;
  std::vector<std::string> unsets;
  std::string controller;
};

// --controller generated:DIR: the folder's compiled step flies every run instead of the
// library controller.
void replace_controller(std::vector<report::BatchRun>& runs, const std::string& spec) {
  if (spec.empty() || spec == "library") return;
  const std::string tag = "generated:";
  if (spec.rfind(tag, 0) != 0 || spec.size() == tag.size()) {
    throw CodegenError(CodegenError::Kind::kBadOptions,
                       "--controller '" + spec +
                           "': give generated:DIR (a folder written by smc codegen) or library");
  }
  for (report::BatchRun& run : runs) compose::fly_generated(run.job, spec.substr(tag.size()));
}

int run(const Args& args) {
  std::vector<report::BatchRun> runs = report::prepare_batch(
      args.configs, args.sets, PluginSearchPath::from_environment(), args.unsets);
  replace_controller(runs, args.controller);
  nlohmann::json summaries = nlohmann::json::array();
  const report::BatchVerdict verdict = report::fly_batch(
      runs, {args.out, args.force, args.degrees},
      [&](const report::BatchRun& run, const SimulationResult& result) {
        if (args.json) {
          summaries.push_back(report::summary_json(run.job, result));
        } else {
          report::print_run(std::cout, run.job, result);
        }
      },
      [](const std::string& note) { std::cerr << "smc: warning: " << note << "\n"; });
  if (args.json) {
    std::cout << (runs.size() > 1 ? summaries : summaries[0]).dump(2) << "\n";
  } else if (!args.out.empty()) {
    std::cout << "written to " << args.out << "\n";
  }
  return !verdict.all_completed ? kUnstable : verdict.all_passed ? kOk : kNotPassed;
}

void options(CLI::App& app, Args& args) {
  app.add_option("config", args.configs,
                 "TOML configuration file(s) (omit for the embedded aircraft example 2); "
                 "several make a batch, each run in DIR/<file stem>/");
  app.add_option("-o,--out", args.out,
                 "Write trajectory.csv, summary.json and figures into this folder");
  app.add_flag("--force", args.force, "Replace a non-empty --out folder");
  app.add_flag("--degrees", args.degrees, "Figures with angles (rad, rad/s) in degrees");
  app.add_flag("--json", args.json, "Print summary.json instead of the summary");
  app.add_option("--controller", args.controller,
                 "generated:DIR flies the C that smc codegen wrote into DIR (compiled with $CC "
                 "or cc) instead of the library controller");
  add_config_edits(app, args.sets, args.unsets);
}

}  // namespace simulate_cmd
}  // namespace

const Command& simulate_command() {
  static const Command command = make_command<simulate_cmd::Args>(
      "simulate", "Fly the configured controller against the plant's truth model",
      simulate_cmd::options, simulate_cmd::run);
  return command;
}

}  // namespace smc::cli::command
