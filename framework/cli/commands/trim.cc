// `smc trim [CONFIG] [--json] [-o FILE] [--set key=value]...`

#include <smc/cli/command.h>
#include <sstream>

#include <smc/compose/design_config.h>
#include <smc/compose/operating_config.h>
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
  const compose::Section top = config.top();
  top.allow_only(compose::design_sections());
  const compose::Section plant = top.table("plant");
  if (!plant.present()) {
    throw ConfigError(config.source() + ": missing [plant]: add [plant] with plugin = \"name\"");
  }
  const LoadedPlant loaded =
      compose::load_configured_plant(config, plant, PluginSearchPath::from_environment());
  const PlantInfo& info = loaded.info;
  const compose::Section trim = plant.table("trim");
  const compose::Section schedule = top.table("schedule");
  if (!trim.present() && !schedule.present()) {
    throw ConfigError(config.source() + ": nothing to trim: add [plant.trim] fixing " +
                      std::to_string(info.input_names.size()) + " of the states and inputs, e.g. " +
                      info.state_names.front() + " = 1.0 (the others are solved for)");
  }
  const std::optional<TrimSpec> spec = compose::read_trim(trim, info);
  std::vector<OperatingModel> points;
  std::vector<std::string> titles;
  if (spec || !schedule.present()) {
    points.push_back(compose::configured_operating_model(trim, *loaded.plant, spec));
    titles.push_back("[plant.trim]");
  }
  if (schedule.present()) {
    study::Problem problem;
    if (top.table("reference").has("output")) {
      problem.tracked_outputs = top.table("reference").strings("output");
    }
    problem.schedule = compose::read_schedule(schedule, trim, info, problem.tracked_outputs);
    int k = 0;
    for (ScheduledDesign& p :
         compose::configured_schedule_points(schedule, problem, *loaded.plant)) {
      titles.push_back("[schedule] point " + std::to_string(++k));
      points.push_back(std::move(p.point));
    }
  }
  std::ostringstream text;
  if (args.json) {
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t k = 0; k < points.size(); ++k) {
      nlohmann::json j = report::trim_json(points[k], info);
      j["condition"] = titles[k];
      list.push_back(std::move(j));
    }
    text << (list.size() == 1 ? list.front() : list).dump(2) << "\n";
  } else {
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (k > 0) text << "\n";
      text << titles[k] << ": ";
      report::print_trim(text, points[k], info);
    }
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
