#include <smc/report/tuned_toml.h>

// tuned.toml: the user's own text with what smc tune changed edited in place (toml_edit.h),
// or, when there is no text to edit, the whole tuned configuration.

#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <filesystem>
#include <sstream>

#include <smc/compose/design_config.h>
#include <smc/compose/tune_run.h>
#include <smc/report/toml_edit.h>

namespace smc::report {

using namespace smc::compose;

namespace {

// True when one dotted key is the other or lies inside it ("a.b" and "a.b.c", "a.b[1]").
bool related(const std::string& a, const std::string& b) {
  const auto inside = [](const std::string& outer, const std::string& inner) {
    return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
           (inner[outer.size()] == '.' || inner[outer.size()] == '[');
  };
  return a == b || inside(a, b) || inside(b, a);
}

// A plugin path relative to the configuration's folder, made absolute: tuned.toml is written
// to another folder, and must load the same plant. The relative path it was; empty if none.
std::string make_plugin_path_absolute(Config& tuned, const Config& original) {
  const std::optional<std::string> given =
      original.root().at_path("plant.plugin").value<std::string>();
  if (!given) return "";
  const std::string resolved = plugin_reference(original, *given);
  if (resolved == *given) return "";
  const std::filesystem::path absolute =
      std::filesystem::weakly_canonical(std::filesystem::absolute(resolved));
  tuned.set("plant.plugin", toml::value<std::string>(absolute.string()), "tuned.toml");
  return *given;
}

// Why `key` differs from the file: tuned, the noise seed, or a --set / --unset given to smc
// tune (the configuration tuned, so tuned.toml carries them), or the plugin path made absolute.
std::string change_note(const TuneJob& job, const std::string& key,
                        const std::string& relative_plugin) {
  std::vector<std::string> notes;
  if (key == "plant.plugin" && !relative_plugin.empty()) {
    return "made absolute, as tuned.toml is in another folder (the path was relative to " +
           job.config->base_dir().string() + ")";
  }
  for (const study::TuneVariable& v : job.setup.spec.variables) {
    if (related(v.key, key)) {
      notes.push_back(v.key + " tuned in [" + format_number(v.lower) + ", " +
                      format_number(v.upper) + "]" + (v.log ? " (log scale)" : ""));
    }
  }
  if (notes.empty() && related("simulation.noise.seed", key)) {
    notes.push_back("the noise of scenario '" + job.scenarios->name(0) +
                    "' (each scenario's seed is derived from tune.seed)" +
                    (job.setup.spec.realizations > 1 ? ", its realization 0" : ""));
  }
  if (notes.empty()) {
    for (const auto& [set, source] : job.config->overrides()) {
      if (related(set, key)) notes.push_back("from " + source);
    }
  }
  return notes.empty() ? "changed by smc tune" : join(notes, "; ");
}

}  // namespace

std::string tuned_toml(const TuneJob& job, const study::TuneResult& r) {
  std::ostringstream out;
  const study::OptimizerOptions& o = job.setup.spec.optimizer;
  std::vector<std::string> names;
  for (std::size_t k = 0; k < job.scenarios->size(); ++k) names.push_back(job.scenarios->name(k));
  out << "# Tuned by `smc tune " << job.config_source << "` over the scenarios " << join(names)
      << "\n# with " << o.global << " + " << o.local << ", " << r.evaluations
      << " evaluations, seed " << o.seed << ".\n# " << tuning_verdict(job, r) << "\n";
  Config tuned = job.scenarios->tuned(r.best.values);
  const std::string relative_plugin = make_plugin_path_absolute(tuned, *job.config);
  std::string failure;
  if (const std::string* text = job.config->text()) {
    try {
      const std::string edited = edit_toml(*text, tuned.root(), [&](const std::string& key) {
        return change_note(job, key, relative_plugin);
      });
      out << "# Below, " << job.config_source
          << " as written, with each value smc tune changed (tuned, or given by --set or "
             "--unset) edited in and commented.\n\n"
          << edited;
      return out.str();
    } catch (const TomlEditError& e) {
      failure = e.what();
    }
  }
  if (failure.empty()) {
    out << "# No file was given (" << job.config_source
        << "): below, the whole configuration tuned, with the tuned values.\n";
  } else {
    out << "# " << job.config_source << " could not be edited in place (" << failure
        << "): below, the whole configuration tuned, with the tuned values.\n";
  }
  for (std::size_t i = 0; i < r.best.values.size(); ++i) {
    const study::TuneVariable& v = job.setup.spec.variables[i];
    out << "# " << v.key << " = " << format_number(r.best.values[i], 17) << ": tuned in ["
        << format_number(v.lower) << ", " << format_number(v.upper) << "]"
        << (v.log ? " (log scale)" : "") << " from " << format_number(r.start.values[i], 6) << "\n";
  }
  if (const toml::node* seed = toml::at_path(tuned.root(), "simulation.noise.seed").node()) {
    out << "# simulation.noise.seed = " << seed->value<std::int64_t>().value_or(0)
        << ": the noise of scenario '" << job.scenarios->name(0)
        << "' (each scenario's is derived from tune.seed)"
        << (job.setup.spec.realizations > 1
                ? ", its realization 0 of the " + std::to_string(job.setup.spec.realizations) +
                      " tuned on"
                : std::string())
        << "\n";
  }
  out << "\n" << tuned.toml_text();
  return out.str();
}

}  // namespace smc::report
