#pragma once
// Shared by the code generator's tests: a shipped configuration prepared, generated into a
// folder in one precision, and the host's tools run on it.

#include <smc/codegen/generate.h>
#include <smc/compose/codegen_job.h>
#include <smc/output/atomic_write.h>

#include <support/real_plugins.h>
#include <support/run_command.h>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <smc/report/batch.h>

namespace smc::test::codegen_support {

/// A shipped example, plants/<plant>/examples/<name>.toml.
inline std::string example(const std::string& plant, const std::string& name) {
  return std::string(SMC_PLANTS_DIR) + "/" + plant + "/examples/" + name + ".toml";
}

/// The job of `file` with `sets` applied, as `smc` prepares it.
inline compose::SimulationJob job(const std::string& file,
                                  const std::vector<std::string>& sets = {},
                                  const std::vector<std::string>& unsets = {}) {
  return report::prepare_batch({file}, sets, real_plugins(), unsets).front().job;
}

/// A generated folder and what went into it.
struct Generated {
  std::unique_ptr<TempDir> dir;
  codegen::ControllerSpec spec;
  codegen::Target target;
  std::filesystem::path folder() const { return dir->path(); }
  std::filesystem::path c_file() const { return folder() / (target.prefix + ".c"); }
};

/// `job`'s controller generated into a fresh folder.
inline Generated generate(const compose::SimulationJob& job, codegen::Real real,
                          const std::string& prefix = "smc_controller", bool clamp = true) {
  Generated g;
  g.dir = std::make_unique<TempDir>();
  g.target.prefix = prefix;
  g.target.real = real;
  g.spec = compose::codegen_spec(job, "test", {256, clamp, real == codegen::Real::kFloat});
  for (const codegen::GeneratedFile& f : codegen::generate(g.spec, g.target)) {
    output::atomic_write(g.folder() / f.name, f.text);
  }
  return g;
}

/// A host program from `code` (C99, written as `name`.c beside the generated files) linked with
/// the generated controller, built with gcc -O2 -ffp-contract=off, and run: its exit code and
/// output. A failed build is reported as exit code -2 with the compiler's words in `err`.
inline CommandResult build_and_run(const Generated& g, const std::string& name,
                                   const std::string& code) {
  const auto source = g.dir->write(name + ".c", code);
  const auto exe = g.folder() / name;
  CommandResult build = run_shell("gcc -std=c99 -O2 -ffp-contract=off -I" + sh(g.folder()) + " " +
                                  sh(source) + " " + sh(g.c_file()) + " -lm -o " + sh(exe));
  if (build.exit_code != 0) {
    build.exit_code = -2;
    return build;
  }
  return run_shell(sh(exe));
}

/// Whether a program is on PATH.
inline bool have(const std::string& program) {
  return run_shell("command -v " + program + " >/dev/null").exit_code == 0;
}

}  // namespace smc::test::codegen_support
