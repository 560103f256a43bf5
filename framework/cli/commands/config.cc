// `smc config show [CONFIG] [--set KEY=VALUE ...] [--unset KEY ...]`: the configuration a
// command would read, edits applied, as TOML.

#include <smc/base/error.h>
#include <smc/cli/command.h>
#include <iostream>

#include <smc/compose/design_config.h>

namespace smc::cli::command {

namespace {
namespace config_cmd {

struct Args {
  std::string action;
  std::string config;
  std::vector<std::string> sets;
  std::vector<std::string> unsets;
};

int run(const Args& args) {
  if (args.action != "show") {
    throw Error("smc config: unknown action '" + args.action + "'; the action is 'show': " +
                "smc config show [CONFIG] [--set KEY=VALUE] [--unset KEY]");
  }
  std::cout << compose::load_config(args.config, args.sets, args.unsets).toml_text();
  return kOk;
}

void options(CLI::App& app, Args& args) {
  app.add_option("action", args.action, "show: print the effective configuration as TOML")
      ->required();
  app.add_option("config", args.config,
                 "TOML configuration file (omit for the embedded aircraft example 2)");
  add_config_edits(app, args.sets, args.unsets);
}

}  // namespace config_cmd
}  // namespace

const Command& config_command() {
  static const Command command = make_command<config_cmd::Args>(
      "config", "Show the configuration a command would read, --set and --unset applied, as TOML",
      config_cmd::options, config_cmd::run);
  return command;
}

}  // namespace smc::cli::command
