#include <smc/compose/operating_config.h>

#include <smc/base/error.h>
#include <smc/base/nearest.h>
#include <smc/study/evaluate.h>
#include <cmath>

namespace smc::compose {

namespace {

std::vector<std::string> channel_names(const PlantInfo& info) {
  std::vector<std::string> names = info.state_names;
  names.insert(names.end(), info.input_names.begin(), info.input_names.end());
  return names;
}

// The keys of `table` but `start`, as (name, value); `start` as the guesses.
void read_condition(const Section& table, const PlantInfo& info, TrimSpec& spec) {
  std::vector<std::string> allowed = channel_names(info);
  allowed.push_back("start");
  table.allow_only(allowed);
  const auto put = [](std::vector<std::pair<std::string, double>>& list, const std::string& name,
                      double value) {
    for (auto& [key, v] : list) {
      if (key == name) {
        v = value;
        return;
      }
    }
    list.emplace_back(name, value);
  };
  for (const std::string& key : table.keys()) {
    if (key == "start") continue;
    const double value = table.number(key);
    table.check_magnitude(key, value, 1e100);
    put(spec.fixed, key, value);
  }
  if (!table.has("start")) return;
  const Section start = table.table("start");
  if (!start.present()) {
    throw table.error("start",
                      "must be a table of initial guesses by state or input name, "
                      "e.g. start = { " +
                          info.state_names.front() + " = 1.0 }");
  }
  start.allow_only(channel_names(info));
  for (const std::string& key : start.keys()) {
    const double value = start.number(key);
    start.check_magnitude(key, value, 1e100);
    put(spec.start, key, value);
  }
}

// A trim's refusal located at the table that asked for it.
[[noreturn]] void rethrow_trim(const std::exception& e, const Section& at) {
  if (const auto* design = dynamic_cast<const DesignError*>(&e)) {
    throw DesignError(design->stage(), at.error(e.what()).what());
  }
  throw at.error(e.what());
}

}  // namespace

std::optional<TrimSpec> read_trim(const Section& trim, const PlantInfo& info) {
  if (!trim.present()) return std::nullopt;
  TrimSpec spec;
  read_condition(trim, info, spec);
  return spec;
}

OperatingModel configured_operating_model(const Section& trim, const Plant& plant,
                                          const std::optional<TrimSpec>& spec) {
  if (!spec) return operating_model(plant, spec);
  try {
    return operating_model(plant, spec);
  } catch (const InvalidArgument& e) {
    rethrow_trim(e, trim);
  } catch (const DesignError& e) {
    rethrow_trim(e, trim);
  }
}

std::optional<study::ScheduleSpec> read_schedule(const Section& schedule, const Section& trim,
                                                 const PlantInfo& info,
                                                 const std::vector<std::string>& tracked) {
  if (!schedule.present()) return std::nullopt;
  schedule.allow_only({"variable", "points"});
  study::ScheduleSpec spec;
  const std::string variable = schedule.string("variable");
  if (variable == "reference") {
    if (tracked.empty()) {
      throw schedule.error("variable",
                           "\"reference\" schedules on the command of the tracked "
                           "output, and there is none: add [reference] output, or "
                           "schedule on a state");
    }
    spec.on = ScheduleOn::kReference;
  } else {
    if (!position_of(info.state_names, variable)) {
      std::vector<std::string> choices = info.state_names;
      choices.push_back("reference");
      throw schedule.error("variable", "'" + variable + "' is neither a state nor \"reference\"" +
                                           did_you_mean(variable, choices) +
                                           "; the states are: " + join(info.state_names));
    }
    spec.on = ScheduleOn::kState;
    spec.state = variable;
  }
  if (!schedule.has("points")) {
    throw schedule.error("variable",
                         "a schedule needs points = [ {...}, {...} ], the trim "
                         "conditions to design at");
  }
  const std::vector<Section> points = schedule.tables("points");
  if (points.size() < 2) {
    throw schedule.error("points", "has " + std::to_string(points.size()) +
                                       " point; a schedule interpolates between at least two "
                                       "(without one, use [plant.trim] alone)");
  }
  // Each point fixes its own values; it inherits only the guesses of [plant.trim.start].
  TrimSpec base;
  if (trim.present()) read_condition(trim, info, base);
  base.fixed.clear();
  for (const Section& point : points) {
    TrimSpec spec_k = base;
    read_condition(point, info, spec_k);
    for (const auto& [name, value] : spec_k.fixed) {
      std::erase_if(spec_k.start,
                    [&name = name](const auto& guess) { return guess.first == name; });
    }
    spec.points.push_back(std::move(spec_k));
  }
  return spec;
}

std::vector<ScheduledDesign> configured_schedule_points(const Section& schedule,
                                                        const study::Problem& problem,
                                                        const Plant& plant) {
  if (!problem.schedule) return {};
  const std::vector<Section> points = schedule.tables("points");
  // Each point trimmed once, a failure located at its table.
  std::vector<OperatingModel> trimmed;
  for (std::size_t k = 0; k < problem.schedule->points.size(); ++k) {
    trimmed.push_back(configured_operating_model(points.at(k), plant, problem.schedule->points[k]));
  }
  try {
    return study::schedule_points(problem, plant.info().state_names, std::move(trimmed));
  } catch (const InvalidArgument& e) {
    throw schedule.error("points", e.what());
  }
}

}  // namespace smc::compose
