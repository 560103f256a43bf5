// `smc reproduce [--out DIR] [--force] [--json]`: the paper's examples against its claims.

#include <smc/cli/command.h>
#include <iostream>
#include <sstream>

#include <smc/compose/atomic_write.h>
#include <smc/compose/output_dir.h>
#include <smc/compose/progress.h>
#include <smc/compose/run_files.h>
#include <smc/paper/reproduce.h>
#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

namespace smc::cli::command {

namespace {
namespace reproduce_cmd {

struct Args {
  std::string out;
  bool force = false;
  bool json = false;
};

int run(const Args& args) {
  if (!args.out.empty()) compose::check_output_dir(args.out, args.force);
  compose::Progress progress("reproduce", 2 * paper::case_count());
  const paper::Reproduction r = paper::reproduce(PluginSearchPath::from_environment(), &progress);
  if (!args.out.empty()) {
    std::vector<std::string> notes(r.cases.size());
    compose::write_staged(args.out, [&](const std::filesystem::path& stage) {
      // The cases' folders are written in parallel: drawing figures is most of the time.
      std::atomic<std::size_t> next{0};
      std::atomic<std::size_t> written{0};
      std::vector<std::exception_ptr> failures(r.cases.size());
      const auto writer = [&] {
        for (std::size_t i = next++; i < r.cases.size(); i = next++) {
          try {
            const std::filesystem::path dir = stage / r.cases[i].id;
            std::filesystem::create_directory(dir);
            compose::write_run(dir, r.cases[i].job, r.cases[i].result, notes[i]);
            progress.update(r.cases.size() + ++written, 0.0, "figures");
          } catch (...) {
            failures[i] = std::current_exception();
          }
        }
      };
      std::vector<std::thread> threads(std::max(2u, std::thread::hardware_concurrency()));
      for (std::thread& t : threads) t = std::thread(writer);
      for (std::thread& t : threads) t.join();
      progress.finish();
      for (const std::exception_ptr& failure : failures) {
        if (failure) std::rethrow_exception(failure);
      }
      std::ostringstream text;
      paper::print_claims(text, r);
      compose::atomic_write(stage / "claims.txt", text.str());
      compose::atomic_write(stage / "claims.md", paper::claims_markdown(r));
      compose::atomic_write(stage / "claims.json", paper::reproduction_json(r).dump(2) + "\n");
    });
    for (std::size_t i = 0; i < notes.size(); ++i) {
      if (!notes[i].empty())
        std::cerr << "smc: warning: " << r.cases[i].id << ": " << notes[i] << "\n";
    }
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
  return kOk;
}

void options(CLI::App& app, Args& args) {
  app.add_option("-o,--out", args.out,
                 "Write every case's trajectory, summary and figures into this folder");
  app.add_flag("--force", args.force, "Replace a non-empty --out folder");
  app.add_flag("--json", args.json, "Print claims.json instead of the table");
}

}  // namespace reproduce_cmd
}  // namespace

const Command& reproduce_command() {
  static const Command command = make_command<reproduce_cmd::Args>(
      "reproduce", "Fly every example of the paper and print its claims against our measurements",
      reproduce_cmd::options, reproduce_cmd::run);
  return command;
}

}  // namespace smc::cli::command
