// The `smc` command-line tool: a table of commands (framework/cli/commands/), one per file.

#include <smc/base/cluster.h>
#include <smc/base/error.h>
#include <smc/base/nearest.h>
#include <smc/cli/command.h>
#include <iostream>
#include <optional>
#include <utility>
#include <vector>

namespace {

using Table = std::vector<std::pair<CLI::App*, std::function<int()>>>;

// CLI11 would say only "A subcommand is required" for a missing or misspelt one: the exit
// status of such a line, or none.
std::optional<int> refuse_unknown_command(int argc, char** argv,
                                          const std::vector<std::string>& names) {
  if (argc == 1) {
    std::cerr << "smc: error: give a command; the commands are: " << smc::join(names)
              << "\nRun 'smc --help' for what each does.\n";
    return 2;
  }
  if (argv[1][0] != '-' && !smc::position_of(names, argv[1])) {
    std::cerr << "smc: error: " << smc::no_such_name("command", argv[1], names)
              << "\nRun 'smc --help' for what each does.\n";
    return 2;
  }
  return std::nullopt;
}

// Under mpirun or srun with several ranks, only the studies spread; any other command
// would run once per rank, writing the same files. The exit status when refused, or none.
std::optional<int> refuse_on_ranks(char** argv, const std::vector<std::string>& spreading) {
  const std::string ranks = smc::launcher_ranks();
  if (ranks.empty() || ranks == "1" || argv[1][0] == '-' || smc::position_of(spreading, argv[1])) {
    return std::nullopt;
  }
  // Rank 0 reports and fails the job; the others leave first, quietly, with 0 (one that
  // exited non-zero first would make mpirun end rank 0 before it prints).
  if (smc::launcher_rank() != "0") return 0;
  std::cerr << "smc: error: smc " << argv[1] << " runs in one process, not on " << ranks
            << " ranks: run it without mpirun or srun (" << smc::join(spreading)
            << " spread over ranks)\n";
  return 2;
}

// Runs the command parsed, its errors printed as the exit status says.
int run_parsed(const Table& table) {
  try {
    for (const auto& [sub, run] : table) {
      if (*sub) return run();
    }
  } catch (const smc::FollowerExit&) {
    // A rank other than 0 stopped with rank 0, which reports and exits non-zero: exiting
    // non-zero here first would make mpirun end rank 0 before it prints.
    return 0;
  } catch (const smc::Error& e) {
    std::cerr << "smc: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "smc: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"smc: design and simulate sliding-mode controllers"};
  app.set_version_flag("--version", std::string("smc ") + SMC_VERSION);
  app.require_subcommand(1);

  Table table;
  std::vector<std::string> names;
  std::vector<std::string> spreading;  // The studies, which spread over ranks.
  for (const smc::cli::Command& command : smc::cli::commands()) {
    CLI::App* sub = app.add_subcommand(command.name, command.summary);
    table.emplace_back(sub, command.attach(*sub));
    names.push_back(command.name);
    if (command.spreads_over_ranks) spreading.push_back(command.name);
  }
  if (const std::optional<int> rc = refuse_unknown_command(argc, argv, names)) return *rc;
  if (const std::optional<int> rc = refuse_on_ranks(argv, spreading)) return *rc;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return run_parsed(table);
}
