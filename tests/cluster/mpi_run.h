#pragma once
// Runs a command under mpirun on this machine. CI runs as root: OpenMPI's documented
// allow-run-as-root variables are set here, for these commands only.

#include <support/run_command.h>
#include <string>

namespace smc::test {

/// `mpirun --oversubscribe -n ranks command`; `options` go to mpirun (e.g. "-x VAR=value").
inline CommandResult run_mpi(int ranks, const std::string& command,
                             const std::string& options = "") {
  return run_shell(
      "env -u SMC_PLUGIN_PATH OMPI_ALLOW_RUN_AS_ROOT=1 "
      "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '" +
      std::string(SMC_MPIEXEC) + "' --oversubscribe --bind-to none " + options + " -n " +
      std::to_string(ranks) + " " + command);
}

}  // namespace smc::test
