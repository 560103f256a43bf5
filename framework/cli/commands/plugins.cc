// `smc plugins [NAME] [--json] [--check REF...]`: the plugins on the search path, one described, or
// checks.

#include <smc/base/error.h>
#include <smc/cli/command.h>
#include <iostream>
#include <nlohmann/json.hpp>

#include <smc/report/plugin_card.h>
#include <smc/report/plugins_report.h>

namespace smc::cli::command {

namespace {
namespace plugins_cmd {

struct Args {
  bool json = false;
  std::vector<std::string> check;
  std::string name;
};

int card(const Args& args) {
  const nlohmann::json c =
      report::plugin_card_json(args.name, PluginSearchPath::from_environment());
  if (args.json) {
    std::cout << c.dump(2) << "\n";
  } else {
    report::print_plugin_card(std::cout, c);
  }
  return kOk;
}

int list(const Args& args) {
  const PluginSearchPath path = PluginSearchPath::from_environment();
  const auto listing = list_plugins(path);
  if (args.json) {
    std::cout << report::plugins_json(listing, path).dump(2) << "\n";
  } else {
    report::print_plugins(std::cout, listing, path);
  }
  return kOk;
}

int check(const Args& args) {
  const PluginSearchPath path = PluginSearchPath::from_environment();
  bool all = true;
  nlohmann::json reports = nlohmann::json::array();
  for (const std::string& ref : args.check) {
    const PlantCheckReport report = report::check_plugin_ref(ref, path);
    all = all && report.passed();
    if (args.json) {
      reports.push_back(report::check_report_json(report));
    } else {
      std::cout << format_report(report);
    }
  }
  if (args.json) std::cout << reports.dump(2) << "\n";
  return all ? kOk : kFailed;
}

int run(const Args& args) {
  if (!args.name.empty() && !args.check.empty()) {
    throw Error("smc plugins NAME shows one plugin and --check checks some: give one or the other");
  }
  return !args.name.empty() ? card(args) : args.check.empty() ? list(args) : check(args);
}

void options(CLI::App& app, Args& args) {
  app.add_option("name", args.name,
                 "Show one plugin (a name or a library path): its parameters, states, inputs, "
                 "limits and operating point");
  app.add_flag("--json", args.json, "Print the listing (or the plugin) as JSON");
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
