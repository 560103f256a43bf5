// `smc trim [CONFIG] [--json] [-o FILE] [--set key=value]...`

#include <smc/cli/command.h>
#include <sstream>

#include <smc/compose/design_config.h>
#include <smc/compose/trim_config.h>
#include <smc/report/operating_report.h>

namespace smc::cli::command {

namespace {
namespace trim_cmd {

struct Args {
  std::string config;
  bool json = false;
  std::string output;
  std::vector<std::string> sets;
  std::vector<std::string> unsets;
};

int run(const Args& args) {
  const compose::Config config = compose::load_config(args.config, args.sets, args.unsets);
  const compose::TrimJob job = compose::prepare_trim(config, PluginSearchPath::from_environment());
  std::ostringstream text;
  if (args.json) {
    text << report::trim_job_json(job).dump(2) << "\n";
  } else {
    report::print_trim_job(text, job);
  }
  print_or_write(text.str(), args.output);
  return kOk;
}

void options(CLI::App& app, Args& args) {
  app.add_option("config", args.config, "TOML configuration file with [plant.trim] or [schedule]");
  app.add_flag("--json", args.json, "Print JSON instead of the summary");
  app.add_option("-o,--out", args.output,
                 "Write to this file (atomically) instead of standard output");
  add_config_edits(app, args.sets, args.unsets);
}

}  // namespace trim_cmd
}  // namespace

const Command& trim_command() {
  static const Command command = make_command<trim_cmd::Args>(
      "trim", "Find the equilibrium f(x, u) = 0 that [plant.trim] fixes, and the model there",
      trim_cmd::options, trim_cmd::run);
  return command;
}

}  // namespace smc::cli::command
