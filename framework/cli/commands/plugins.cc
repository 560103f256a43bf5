// `smc plugins [--json] [--check REF...]`: the plugins on the search path, or checks of some.

#include <smc/cli/command.h>
#include <iostream>
#include <nlohmann/json.hpp>

#include <smc/compose/plugins_report.h>

namespace smc::cli::command {

namespace {
namespace plugins_cmd {

struct Args {
  bool json = false;
  std::vector<std::string> check;
};

int list(const Args& args) {
  const PluginSearchPath path = PluginSearchPath::from_environment();
  const auto listing = list_plugins(path);
  if (args.json) {
    std::cout << compose::plugins_json(listing, path).dump(2) << "\n";
  } else {
    compose::print_plugins(std::cout, listing, path);
  }
  return kOk;
}

int check(const Args& args) {
  const PluginSearchPath path = PluginSearchPath::from_environment();
  bool all = true;
  nlohmann::json reports = nlohmann::json::array();
  for (const std::string& ref : args.check) {
    const PlantCheckReport report = compose::check_plugin_ref(ref, path);
    all = all && report.passed();
    if (args.json) {
      reports.push_back(compose::check_report_json(report));
    } else {
      std::cout << format_report(report);
    }
  }
  if (args.json) std::cout << reports.dump(2) << "\n";
  return all ? kOk : kFailed;
}

int run(const Args& args) {
  return args.check.empty() ? list(args) : check(args);
}

void options(CLI::App& app, Args& args) {
  app.add_flag("--json", args.json, "Print the listing as JSON");
  app.add_option("--check", args.check,
                 "Check these plugins (paths or names): load, metadata, linear model against "
                 "derivatives, finiteness; exit 1 if any fails");
}

}  // namespace plugins_cmd
}  // namespace

const Command& plugins_command() {
  static const Command command = make_command<plugins_cmd::Args>(
      "plugins", "List the plant plugins on the search path, or check some", plugins_cmd::options,
      plugins_cmd::run);
  return command;
}

}  // namespace smc::cli::command
