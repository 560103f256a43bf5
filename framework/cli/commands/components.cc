// `smc components [--json]`: every designer, reaching law, smoothing, reference and integrator.

#include <smc/cli/command.h>
#include <iostream>
#include <memory>

#include <smc/compose/components_report.h>

namespace smc::cli::command {

const Command& components_command() {
  static const Command command{
      "components", "List the designers, reaching laws, smoothings, references and integrators",
      [](CLI::App& app) {
        auto json = std::make_shared<bool>(false);
        app.add_flag("--json", *json, "Print the listing as JSON");
        return std::function<int()>([json] {
          if (*json) {
            std::cout << compose::components_json().dump(2) << "\n";
          } else {
            compose::print_components(std::cout);
          }
          return kOk;
        });
      }};
  return command;
}

}  // namespace smc::cli::command
