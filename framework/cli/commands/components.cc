// `smc components [--json | --markdown]`: every designer, reaching law, smoothing, reference
// and integrator.

#include <smc/cli/command.h>
#include <iostream>

#include <smc/report/components_report.h>

namespace smc::cli::command {

namespace {
namespace components_cmd {

struct Args {
  bool json = false;
  bool markdown = false;
};

int run(const Args& args) {
  if (args.json) {
    std::cout << report::components_json().dump(2) << "\n";
  } else if (args.markdown) {
    report::print_components_markdown(std::cout);
  } else {
    report::print_components(std::cout);
  }
  return kOk;
}

void options(CLI::App& app, Args& args) {
  CLI::Option* json = app.add_flag("--json", args.json, "Print the listing as JSON");
  app.add_flag("--markdown", args.markdown,
               "Print the manual's component reference (docs/reference/components.md)")
      ->excludes(json);
}

}  // namespace components_cmd
}  // namespace

const Command& components_command() {
  static const Command command = make_command<components_cmd::Args>(
      "components", "List the designers, reaching laws, smoothings, references and integrators",
      components_cmd::options, components_cmd::run);
  return command;
}

}  // namespace smc::cli::command
