// The `smc` command-line tool: parses arguments, calls compose, prints and writes.

#include <smc/base/error.h>
#include <smc/plant_check.h>
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <smc/compose/atomic_write.h>
#include <smc/compose/components_report.h>
#include <smc/compose/config.h>
#include <smc/compose/design_config.h>
#include <smc/compose/new_plant.h>
#include <smc/compose/report.h>
#include <smc/compose/run_output.h>
#include <smc/compose/simulate_config.h>
#include <smc/paper/reproduce.h>

namespace {

using namespace smc;

struct DesignArgs {
  std::string config;
  bool json = false;
  std::string output;
  std::vector<std::string> sets;
};

compose::Config load_config(const std::string& file, const std::vector<std::string>& sets) {
  compose::Config config =
      file.empty() ? compose::Config::from_string(compose::default_design_config(),
                                                  "<embedded default: paper example 2>", ".")
                   : compose::Config::from_file(file);
  for (const auto& assignment : sets) config.apply_override(assignment);
  return config;
}

int run_design(const DesignArgs& args) {
  const compose::Config config = load_config(args.config, args.sets);
  const compose::DesignJob job = compose::run_design(config, PluginSearchPath::from_environment());
  std::ostringstream text;
  if (args.json) {
    text << compose::design_json(job).dump(2) << "\n";
  } else {
    compose::print_design(text, job);
  }
  if (args.output.empty()) {
    std::cout << text.str();
  } else {
    compose::atomic_write(args.output, text.str());
  }
  return 0;
}

struct SimulateArgs {
  std::vector<std::string> configs;
  std::string out;
  bool force = false;
  bool json = false;
  std::vector<std::string> sets;
};

// Exit status of a run that did not complete (diverged or plant error): a result, not an error.
constexpr int kUnstable = 4;

int run_simulate(const SimulateArgs& args) {
  // Every configuration is checked (and designed) before anything is flown or written.
  std::vector<std::string> files = args.configs;
  if (files.empty()) files.push_back("");
  std::vector<compose::SimulationJob> jobs;
  std::vector<std::string> names;
  for (const std::string& file : files) {
    jobs.push_back(compose::prepare_simulation(load_config(file, args.sets),
                                               PluginSearchPath::from_environment()));
    names.push_back(file.empty() ? "example2" : std::filesystem::path(file).stem().string());
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k) {
      if (names[k] == names[i]) {
        throw Error("two configurations are named '" + names[i] +
                    "': their run folders would collide; rename one");
      }
    }
  }
  if (!args.out.empty()) compose::check_output_dir(args.out, args.force);
  // A batch of several runs writes DIR/<config stem>/; a failed run does not stop the others.
  const bool batch = jobs.size() > 1;
  bool all_stable = true;
  nlohmann::json summaries = nlohmann::json::array();
  // Flies every job; with a stage, writes each run into it.
  const auto fly = [&](const std::filesystem::path& stage) {
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const SimulationResult result = compose::run_simulation(jobs[i]);
      all_stable = all_stable && result.stable();
      if (!stage.empty()) {
        const std::filesystem::path dir = batch ? stage / names[i] : stage;
        std::filesystem::create_directories(dir);
        std::string note;
        compose::write_run(dir, jobs[i], result, note);
        if (!note.empty()) std::cerr << "smc: warning: " << note << "\n";
      }
      if (args.json) {
        summaries.push_back(compose::summary_json(jobs[i], result));
      } else {
        compose::print_run(std::cout, jobs[i], result);
      }
    }
  };
  if (args.out.empty()) {
    fly({});
  } else {
    compose::write_staged(args.out, fly);
  }
  if (args.json) {
    std::cout << (batch ? summaries : summaries[0]).dump(2) << "\n";
  } else if (!args.out.empty()) {
    std::cout << "written to " << args.out << "\n";
  }
  return all_stable ? 0 : kUnstable;
}

struct ReproduceArgs {
  std::string out;
  bool force = false;
  bool json = false;
};

int run_reproduce(const ReproduceArgs& args) {
  if (!args.out.empty()) compose::check_output_dir(args.out, args.force);
  const paper::Reproduction r = paper::reproduce(PluginSearchPath::from_environment());
  if (!args.out.empty()) {
    std::string note;
    compose::write_staged(args.out, [&](const std::filesystem::path& stage) {
      for (const paper::ReproductionCase& c : r.cases) {
        const std::filesystem::path dir = stage / c.id;
        std::filesystem::create_directory(dir);
        compose::write_run(dir, c.job, c.result, note);
      }
      std::ostringstream text;
      paper::print_claims(text, r);
      compose::atomic_write(stage / "claims.txt", text.str());
      compose::atomic_write(stage / "claims.md", paper::claims_markdown(r));
      compose::atomic_write(stage / "claims.json", paper::reproduction_json(r).dump(2) + "\n");
    });
    if (!note.empty()) std::cerr << "smc: warning: " << note << "\n";
  }
  if (args.json) {
    std::cout << paper::reproduction_json(r).dump(2) << "\n";
  } else {
    paper::print_claims(std::cout, r);
    if (!args.out.empty()) {
      std::cout << "Figures, trajectories and summaries of every case are in " << args.out
                << "/<case>/; the table is in " << args.out << "/claims.md\n";
    }
  }
  return 0;
}

// `smc plugins --check REF...`: a name on the search path or a path to a library.
int run_check(const std::vector<std::string>& refs, bool json) {
  const PluginSearchPath path = PluginSearchPath::from_environment();
  bool all = true;
  nlohmann::json reports = nlohmann::json::array();
  for (const std::string& ref : refs) {
    PlantCheckReport report;
    try {
      report = check_plugin_isolated(resolve_plugin(ref, path));
    } catch (const PluginError& e) {
      report.path = ref;
      report.items.push_back({PlantCheckItem::Level::kFailure, "load", e.what()});
    }
    all = all && report.passed();
    if (json) {
      nlohmann::json items = nlohmann::json::array();
      for (const auto& item : report.items) {
        items.push_back(
            {{"level",
              item.level == PlantCheckItem::Level::kPass
                  ? "pass"
                  : (item.level == PlantCheckItem::Level::kWarning ? "warning" : "failure")},
             {"check", item.check},
             {"detail", item.detail}});
      }
      reports.push_back({{"path", report.path.string()},
                         {"plant", report.plant},
                         {"passed", report.passed()},
                         {"items", items}});
    } else {
      std::cout << format_report(report);
    }
  }
  if (json) std::cout << reports.dump(2) << "\n";
  return all ? 0 : 1;
}

int run_plugins(bool json) {
  const PluginSearchPath path = PluginSearchPath::from_environment();
  const auto listing = list_plugins(path);
  if (json) {
    std::cout << compose::plugins_json(listing, path).dump(2) << "\n";
  } else {
    compose::print_plugins(std::cout, listing, path);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"smc: design, simulate and tune sliding-mode controllers"};
  app.set_version_flag("--version", std::string("smc ") + SMC_VERSION);
  app.require_subcommand(1);

  bool plugins_json = false;
  CLI::App* plugins = app.add_subcommand("plugins", "List the plant plugins on the search path");
  plugins->add_flag("--json", plugins_json, "Print the listing as JSON");
  std::vector<std::string> check_refs;
  plugins->add_option("--check", check_refs,
                      "Check these plugins (paths or names): load, metadata, linear model "
                      "against derivatives, finiteness; exit 1 if any fails");

  bool components_json = false;
  CLI::App* components = app.add_subcommand(
      "components", "List the designers, reaching laws, smoothings, references and integrators");
  components->add_flag("--json", components_json, "Print the listing as JSON");

  DesignArgs design_args;
  CLI::App* design = app.add_subcommand(
      "design", "Design the sliding surface and unit-vector law (default: paper example 2)");
  design->add_option("config", design_args.config,
                     "TOML configuration file (omit for the embedded aircraft example 2)");
  design->add_flag("--json", design_args.json, "Print one JSON object instead of the summary");
  design->add_option("-o,--output", design_args.output,
                     "Write to this file (atomically) instead of standard output");
  design
      ->add_option("--set", design_args.sets,
                   "Override a configuration key, e.g. --set reaching.rho=5 (repeatable)")
      ->allow_extra_args(false);

  SimulateArgs simulate_args;
  CLI::App* simulate = app.add_subcommand(
      "simulate", "Fly the configured controller against the plant's truth model");
  simulate->add_option("config", simulate_args.configs,
                       "TOML configuration file(s) (omit for the embedded aircraft example 2); "
                       "several make a batch, each run in DIR/<file stem>/");
  simulate->add_option("--out", simulate_args.out,
                       "Write trajectory.csv, summary.json and figures into this folder");
  simulate->add_flag("--force", simulate_args.force, "Replace a non-empty --out folder");
  simulate->add_flag("--json", simulate_args.json, "Print summary.json instead of the summary");
  simulate
      ->add_option("--set", simulate_args.sets,
                   "Override a configuration key, e.g. --set smoothing.delta=0 (repeatable)")
      ->allow_extra_args(false);

  ReproduceArgs reproduce_args;
  CLI::App* reproduce = app.add_subcommand(
      "reproduce", "Fly every example of the paper and print its claims against our measurements");
  reproduce->add_option("--out", reproduce_args.out,
                        "Write every case's trajectory, summary and figures into this folder");
  reproduce->add_flag("--force", reproduce_args.force, "Replace a non-empty --out folder");
  reproduce->add_flag("--json", reproduce_args.json, "Print claims.json instead of the table");

  std::string new_name;
  std::string new_dir;
  CLI::App* new_plant = app.add_subcommand(
      "new-plant", "Start a plant plugin project: a renamed copy of the template");
  new_plant->add_option("name", new_name, "Plant name, a lower-case identifier")->required();
  new_plant->add_option("dir", new_dir,
                        "Folder to create (default ./NAME); must not exist or be empty");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  try {
    if (*plugins) {
      return check_refs.empty() ? run_plugins(plugins_json) : run_check(check_refs, plugins_json);
    }
    if (*components) {
      if (components_json) {
        std::cout << compose::components_json().dump(2) << "\n";
      } else {
        compose::print_components(std::cout);
      }
      return 0;
    }
    if (*design) return run_design(design_args);
    if (*simulate) return run_simulate(simulate_args);
    if (*reproduce) return run_reproduce(reproduce_args);
    if (*new_plant) {
      const std::string dir = new_dir.empty() ? new_name : new_dir;
      for (const std::string& file : compose::new_plant(new_name, dir)) {
        std::cout << "  " << (std::filesystem::path(dir) / file).string() << "\n";
      }
      std::cout << "Build it against an installed smc:\n"
                << "  cmake -S " << dir << " -B " << dir << "/build -DCMAKE_PREFIX_PATH=<prefix>\n"
                << "  cmake --build " << dir << "/build && ctest --test-dir " << dir << "/build\n";
      return 0;
    }
  } catch (const smc::Error& e) {
    std::cerr << "smc: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "smc: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
