// `smc new-plant NAME [DIR] [--force]`: a plant plugin project, a renamed copy of the template.

#include <smc/cli/command.h>
#include <filesystem>
#include <iostream>

#include <smc/report/new_plant.h>

namespace smc::cli::command {

namespace {
namespace new_plant_cmd {

struct Args {
  std::string name;
  std::string dir;
  bool force = false;
};

int run(const Args& args) {
  const std::string dir = args.dir.empty() ? args.name : args.dir;
  for (const std::string& file : report::new_plant(args.name, dir, args.force)) {
    std::cout << "  " << (std::filesystem::path(dir) / file).string() << "\n";
  }
  std::cout << "Build it against an installed smc:\n"
            << "  cmake -S " << dir << " -B " << dir << "/build -DCMAKE_PREFIX_PATH=<prefix>\n"
            << "  cmake --build " << dir << "/build && ctest --test-dir " << dir << "/build\n";
  return kOk;
}

void options(CLI::App& app, Args& args) {
  app.add_option("name", args.name, "Plant name, a lower-case identifier")->required();
  app.add_option("dir", args.dir, "Folder to create (default ./NAME); must not exist or be empty");
  app.add_flag("--force", args.force, "Replace a non-empty DIR");
}

}  // namespace new_plant_cmd
}  // namespace

const Command& new_plant_command() {
  static const Command command = make_command<new_plant_cmd::Args>(
      "new-plant", "Start a plant plugin project: a renamed copy of the template",
      new_plant_cmd::options, new_plant_cmd::run);
  return command;
}

}  // namespace smc::cli::command
