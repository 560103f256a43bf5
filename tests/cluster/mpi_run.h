#pragma once
// Runs a command under mpirun on this machine. CI runs as root: OpenMPI's documented
// allow-run-as-root variables are set here, for these commands only.

#include <support/run_command.h>
#include <string>

namespace smc::test {

/// `mpirun --oversubscribe -n ranks command`; `options` go to mpirun (e.g. "-x VAR=value").
/// Under AddressSanitizer the ranks run without its leak check: OpenMPI keeps allocations
/// until exit in plugins it has unloaded by then, which no suppression can name. (The studies
/// are leak-checked in one process by the other tests; every other sanitizer check stays on.)
inline CommandResult run_mpi(int ranks, const std::string& command,
                             const std::string& options = "") {
  return run_shell(
      "env -u SMC_PLUGIN_PATH OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
      "ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\" '" +
      std::string(SMC_MPIEXEC) + "' --oversubscribe --bind-to none " + options + " -n " +
      std::to_string(ranks) + " " + command);
}

}  // namespace smc::test
