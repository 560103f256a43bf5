// `smc codegen [CONFIG] --out DIR [--real float|double] [--prefix NAME] [--vectors N] [--verify]
// [--force] [--set key=value]...`: the configured controller as self-contained C99.

#include <smc/cli/command.h>
#include <smc/codegen/generate.h>
#include <smc/compose/codegen_job.h>
#include <smc/output/output_dir.h>
#include <cstdio>
#include <iostream>

#include <smc/report/batch.h>

namespace smc::cli::command {

namespace {
namespace codegen_cmd {

struct Args {
  std::string config;
  std::string out;
  std::string real = "double";
  std::string prefix = "smc_controller";
  long long vectors = 256;
  bool verify = false;
  bool no_clamp = false;
  bool force = false;
  std::vector<std::string> sets;
  std::vector<std::string> unsets;
};

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

int run(const Args& args) {
  codegen::Target target;
  target.prefix = args.prefix;
  target.real = args.real == "float" ? codegen::Real::kFloat : codegen::Real::kDouble;
  if (const std::string why = codegen::prefix_refusal(target.prefix); !why.empty()) {
    throw CodegenError(CodegenError::Kind::kBadOptions, "--prefix: " + why);
  }
  if (args.vectors < 0 || args.vectors > 100000) {
    throw CodegenError(CodegenError::Kind::kBadOptions,
                       "--vectors " + std::to_string(args.vectors) +
                           " is not a number of samples in 0..100000: give fewer, or 0 for none "
                           "(the default is 256)");
  }
  output::check_output_dir(args.out, args.force);
  std::vector<report::BatchRun> runs = report::prepare_batch(
      {args.config}, args.sets, PluginSearchPath::from_environment(), args.unsets);
  const compose::SimulationJob& job = runs.front().job;
  const std::string name =
      args.config.empty() ? "the embedded default (example 2)" : "`" + args.config + "`";
  codegen::ControllerSpec spec =
      compose::codegen_spec(job, name,
                            {static_cast<std::size_t>(args.vectors), !args.no_clamp,
                             target.real == codegen::Real::kFloat});
  spec.command = "smc codegen " + (args.config.empty() ? std::string() : args.config + " ") +
                 "--out " + args.out + " --prefix " + target.prefix + " --real " + args.real +
                 (args.no_clamp ? " --no-clamp" : "");
  for (const std::string& s : args.unsets) spec.command += " --unset " + s;
  for (const std::string& s : args.sets) spec.command += " --set '" + s + "'";
  const std::vector<codegen::GeneratedFile> files = codegen::generate(spec, target);
  output::write_staged(args.out, [&](const std::filesystem::path& stage) {
    for (const codegen::GeneratedFile& file : files)
      output::atomic_write(stage / file.name, file.text);
  });
  std::cout << "Generated " << target.prefix << " (" << codegen::to_string(target.real) << ", "
            << spec.n << " states, " << spec.m << " inputs, " << spec.p
            << " commands, Ts = " << number(spec.period) << " s) from " << name << " into "
            << args.out << "/:\n";
  for (const codegen::GeneratedFile& file : files) {
    std::cout << "  " << file.name << " (" << file.text.size() << " bytes)\n";
  }
  if (!args.verify) return kOk;
  const compose::BackToBackRun b2b = compose::back_to_back(job, args.out);
  const double tolerance = target.real == codegen::Real::kFloat ? 1e-5 : 1e-13;
  const Eigen::VectorXd rel = b2b.report.relative();
  std::cout << "Back to back over " << b2b.report.samples
            << " samples (the generated step in the loop, the library's beside it):\n";
  for (Eigen::Index j = 0; j < rel.size(); ++j) {
    std::cout << "  " << spec.input_names[static_cast<std::size_t>(j)] << ": largest difference "
              << number(b2b.report.max_abs(j)) << " = " << number(rel(j)) << " of its peak "
              << number(b2b.report.peak(j)) << "\n";
  }
  const bool close = b2b.report.worst_relative() <= tolerance && b2b.report.faults == 0;
  std::cout << "  verdict: generated " << (b2b.generated_verdict.passed() ? "passed" : "not passed")
            << ", library " << (b2b.library_verdict.passed() ? "passed" : "not passed")
            << (b2b.clamps ? " clamped as the step" : "")
            << (b2b.same_verdict() ? " (the same)" : " (DIFFERENT)") << "\n"
            << (b2b.clamp_changes_verdict()
                    ? std::string("  note: clamping the command at the input limits changes the "
                                  "design's verdict (unclamped it ") +
                          (b2b.unclamped_verdict.passed() ? "passes" : "does not pass") +
                          "): the plant's limits act inside its actuator; --no-clamp keeps the "
                          "library's loop\n"
                    : std::string())
            << "  " << (close && b2b.same_verdict() ? "verified" : "NOT verified") << ": within "
            << number(tolerance) << " of each input's peak"
            << (b2b.report.faults > 0 ? ", " + std::to_string(b2b.report.faults) + " faults" : "")
            << "\n";
  return close && b2b.same_verdict() ? kOk : kFailed;
}

void options(CLI::App& app, Args& args) {
  app.add_option("config", args.config,
                 "TOML configuration file (omit for the embedded aircraft example 2)");
  app.add_option("-o,--out", args.out, "Folder to write PREFIX.h, PREFIX.c, the test vectors into")
      ->required();
  app.add_option("--real", args.real, "Precision of the generated arithmetic: double or float")
      ->check(CLI::IsMember({"double", "float"}));
  app.add_option("--prefix", args.prefix,
                 "C identifier for the files and every symbol (default smc_controller)");
  app.add_option("--vectors", args.vectors,
                 "Samples of the library controller written as test vectors (default 256)");
  app.add_flag("--verify", args.verify,
               "Compile the generated C, fly it in the loop beside the library controller, and "
               "report the largest difference");
  app.add_flag("--no-clamp", args.no_clamp,
               "Return the command unclamped, as the library computes it (for a plant whose "
               "limits act inside its actuator model)");
  app.add_flag("--force", args.force, "Replace a non-empty --out folder");
  add_config_edits(app, args.sets, args.unsets);
}

}  // namespace codegen_cmd
}  // namespace

const Command& codegen_command() {
  static const Command command = make_command<codegen_cmd::Args>(
      "codegen", "Generate the configured controller as self-contained C99, proven back to back",
      codegen_cmd::options, codegen_cmd::run);
  return command;
}

}  // namespace smc::cli::command
