// `smc reproduce [--out DIR] [--force] [--json]`: the paper's examples against its claims.

#include <smc/base/nearest.h>
#include <smc/base/parallel.h>
#include <smc/cli/command.h>
#include <iostream>
#include <sstream>

#include <smc/output/atomic_write.h>
#include <smc/output/output_dir.h>
#include <smc/output/progress.h>
#include <smc/output/run_plot.h>
#include <smc/paper/reproduce.h>
#include <smc/report/run_files.h>
#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <thread>

namespace smc::cli::command {

namespace {
namespace reproduce_cmd {

struct Args {
  std::string out;
  bool force = false;
  bool json = false;
};

using Pairs = std::vector<std::pair<std::string, std::string>>;  // ours, printed.

// Each case flown with the printed gains, beside our design of it.
Pairs printed_pairs(const paper::Reproduction& r) {
  Pairs pairs;
  for (const paper::ReproductionCase& c : r.cases) {
    const std::string suffix = "_printed";
    if (c.id.size() > suffix.size() && c.id.ends_with(suffix)) {
      pairs.emplace_back(c.id.substr(0, c.id.size() - suffix.size()), c.id);
    }
  }
  return pairs;
}

// Each distinct note once, with the cases it concerns (one line for gnuplot missing).
void warn_once(const std::vector<std::string>& notes, const paper::Reproduction& r,
               const Pairs& pairs) {
  const std::size_t cases = r.cases.size();
  std::vector<std::pair<std::string, std::vector<std::string>>> distinct;
  for (std::size_t i = 0; i < notes.size(); ++i) {
    if (notes[i].empty()) continue;
    const std::string who = i < cases ? r.cases[i].id : pairs[i - cases].first + "_vs_printed";
    auto same = std::find_if(distinct.begin(), distinct.end(),
                             [&](const auto& d) { return d.first == notes[i]; });
    if (same == distinct.end()) same = distinct.insert(distinct.end(), {notes[i], {}});
    same->second.push_back(who);
  }
  for (const auto& [note, who] : distinct) {
    std::cerr << "smc: warning: " << (who.size() == notes.size() ? "every case" : join(who)) << ": "
              << note << "\n";
  }
}

// Each case's folder, then each case flown with the printed gains beside our design (in
// degrees, as the paper plots): drawn in parallel, drawing being most of the time.
void write_cases(const std::string& out, const paper::Reproduction& r, output::Progress& progress) {
  const Pairs pairs = printed_pairs(r);
  const std::size_t cases = r.cases.size();
  std::vector<std::string> notes(cases + pairs.size());
  output::write_staged(out, [&](const std::filesystem::path& stage) {
    std::filesystem::create_directory(stage / "pairs");
    std::atomic<std::size_t> written{0};
    const auto task = [&](std::size_t i) {
      if (i < cases) {
        const std::filesystem::path dir = stage / r.cases[i].id;
        std::filesystem::create_directory(dir);
        report::write_run(dir, r.cases[i].job, r.cases[i].result, notes[i]);
        progress.update(cases + ++written, 0.0, "figures");
        return;
      }
      const auto& [ours, printed] = pairs[i - cases];
      output::PlotRequest pair;
      pair.runs = {stage / ours, stage / printed};
      pair.labels = {"our design", "printed gains"};
      pair.out = stage / "pairs" / (ours + "_vs_printed");
      pair.degrees = true;
      pair.figures = {"tracking", "states", "actual_inputs"};  // The paper's figures.
      for (const paper::ReproductionCase& c : r.cases) {
        if (c.id == ours) pair.title = c.job.title + " and with the printed gains";
      }
      (void)output::plot_runs(pair, notes[i]);
    };
    parallel_for(cases, task);
    parallel_for(pairs.size(), [&](std::size_t k) { task(cases + k); });
    progress.finish();
    std::ostringstream text;
    paper::print_claims(text, r);
    output::atomic_write(stage / "claims.txt", text.str());
    output::atomic_write(stage / "claims.md", paper::claims_markdown(r));
    output::atomic_write(stage / "claims.json", paper::reproduction_json(r).dump(2) + "\n");
  });
  warn_once(notes, r, pairs);
}

int run(const Args& args) {
  if (!args.out.empty()) output::check_output_dir(args.out, args.force);
  output::Progress progress("reproduce", 2 * paper::case_count());
  const paper::Reproduction r = paper::reproduce(PluginSearchPath::from_environment(), &progress);
  if (!args.out.empty()) write_cases(args.out, r, progress);
  if (args.json) {
    std::cout << paper::reproduction_json(r).dump(2) << "\n";
  } else {
    paper::print_claims(std::cout, r);
    if (!args.out.empty()) {
      std::cout << "Figures, trajectories and summaries of every case are in " << args.out
                << "/<case>/, our design beside the printed gains in " << args.out
                << "/pairs/; the table is in " << args.out << "/claims.md\n";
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
