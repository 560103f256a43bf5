// `smc design [CONFIG] [--json] [-o FILE] [--set key=value]...`

#include <smc/cli/command.h>
#include <sstream>

#include <smc/compose/design_config.h>
#include <smc/report/design_report.h>

namespace smc::cli::command {

namespace {
namespace design_cmd {

struct Args {
  std::string config;
  bool json = false;
  std::string output;
  std::vector<std::string> sets;
  std::vector<std::string> unsets;
};

int run(const Args& args) {
  const compose::DesignJob job =
      compose::run_design(compose::load_config(args.config, args.sets, args.unsets),
                          PluginSearchPath::from_environment());
  std::ostringstream text;
  if (args.json) {
    text << report::design_json(job).dump(2) << "\n";
  } else {
    report::print_design(text, job);
  }
  print_or_write(text.str(), args.output);
  return kOk;
}

void options(CLI::App& app, Args& args) {
  app.add_option("config", args.config,
                 "TOML configuration file (omit for the embedded aircraft example 2)");
  app.add_flag("--json", args.json, "Print one JSON object instead of the summary");
  app.add_option("-o,--out", args.output,
                 "Write to this file (atomically) instead of standard output");
  add_config_edits(app, args.sets, args.unsets);
}

}  // namespace design_cmd
}  // namespace

const Command& design_command() {
  static const Command command = make_command<design_cmd::Args>(
      "design", "Design the sliding surface and the reaching law (default: paper example 2)",
      design_cmd::options, design_cmd::run);
  return command;
}

}  // namespace smc::cli::command
