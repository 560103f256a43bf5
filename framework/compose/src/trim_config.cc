#include <smc/compose/trim_config.h>

#include <smc/base/error.h>
#include <smc/study/problem.h>

#include <smc/compose/design_config.h>
#include <smc/compose/operating_config.h>

namespace smc::compose {

namespace {

// The points of [schedule], trimmed; `trim` gives them their start guesses.
void add_schedule_points(const Section& top, const Section& schedule, const Section& trim,
                         const LoadedPlant& loaded, std::vector<TrimCondition>& out) {
  study::Problem problem;
  if (top.table("reference").has("output")) {
    problem.tracked_outputs = top.table("reference").strings("output");
  }
  problem.schedule = read_schedule(schedule, trim, loaded.info, problem.tracked_outputs);
  int k = 0;
  for (ScheduledDesign& p : configured_schedule_points(schedule, problem, *loaded.plant)) {
    out.push_back({"[schedule] point " + std::to_string(++k), std::move(p.point)});
  }
}

}  // namespace

TrimJob prepare_trim(const Config& config, const PluginSearchPath& path) {
  const Section top = config.top();
  top.allow_only(design_sections());
  const Section plant = plant_section(config);
  TrimJob job;
  job.plant = load_configured_plant(config, plant, path);
  const PlantInfo& info = job.plant.info;
  const Section trim = plant.table("trim");
  const Section schedule = top.table("schedule");
  if (!trim.present() && !schedule.present()) {
    throw ConfigError(config.source() + ": nothing to trim: add [plant.trim] fixing " +
                      std::to_string(info.input_names.size()) + " of the states and inputs, e.g. " +
                      info.state_names.front() + " = 1.0 (the others are solved for)");
  }
  const std::optional<TrimSpec> spec = read_trim(trim, info);
  if (spec || !schedule.present()) {
    job.conditions.push_back(
        {"[plant.trim]", configured_operating_model(trim, *job.plant.plant, spec)});
  }
  if (schedule.present()) add_schedule_points(top, schedule, trim, job.plant, job.conditions);
  return job;
}

}  // namespace smc::compose
