#include <smc/report/batch.h>

#include <smc/base/error.h>

#include <smc/compose/design_config.h>
#include <smc/output/output_dir.h>
#include <smc/output/progress.h>
#include <smc/report/run_files.h>

namespace smc::report {

using namespace smc::compose;
using namespace smc::output;

std::vector<BatchRun> prepare_batch(const std::vector<std::string>& files,
                                    const std::vector<std::string>& overrides,
                                    const PluginSearchPath& path,
                                    const std::vector<std::string>& unsets) {
  std::vector<std::string> sources = files;
  if (sources.empty()) sources.push_back("");
  std::vector<BatchRun> runs;
  for (const std::string& file : sources) {
    std::string name = file.empty() ? "example2" : std::filesystem::path(file).stem().string();
    for (const BatchRun& run : runs) {
      if (run.name == name) {
        throw Error("two configurations are named '" + name +
                    "': their run folders would collide; rename one");
      }
    }
    runs.push_back(
        {std::move(name), prepare_simulation(load_config(file, overrides, unsets), path)});
  }
  return runs;
}

BatchVerdict fly_batch(
    const std::vector<BatchRun>& runs, const BatchOutput& output,
    const std::function<void(const BatchRun&, const SimulationResult&)>& on_result,
    const std::function<void(const std::string&)>& on_warning) {
  if (!output.dir.empty()) check_output_dir(output.dir, output.force);
  const bool several = runs.size() > 1;
  BatchVerdict verdict;
  Progress progress("simulate", runs.size());
  const auto fly = [&](const std::filesystem::path& stage) {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const BatchRun& run = runs[i];
      const SimulationResult result =
          run_simulation(run.job, [&](double fraction) { progress.update(i, fraction, run.name); });
      progress.finish();  // The line is clean for what on_result prints.
      const Verdict v = judge(run.job, result);
      verdict.all_completed = verdict.all_completed && v.completed;
      verdict.all_passed = verdict.all_passed && v.passed();
      if (!stage.empty()) {
        const std::filesystem::path dir = several ? stage / run.name : stage;
        std::filesystem::create_directories(dir);
        std::string note;
        write_run(dir, run.job, result, note, output.degrees);
        if (!note.empty()) on_warning(note);
      }
      on_result(run, result);
    }
  };
  if (output.dir.empty()) {
    fly({});
  } else {
    write_staged(output.dir, fly);
  }
  return verdict;
}

}  // namespace smc::report
