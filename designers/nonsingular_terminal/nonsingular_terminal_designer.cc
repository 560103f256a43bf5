#include <smc/designers/designers.h>
#include <smc/designers/terminal.h>

namespace smc::designer {

const DesignerComponent& nonsingular_terminal_component() {
  static const DesignerComponent c{
      {"nonsingular_terminal",
       "nonsingular terminal surface s = beta e + sig(v)^(p/q) on second-order channels "
       "(Feng, Yu & Man 2002): finite-time convergence with a bounded control",
       terminal_parameter_specs(), ParameterSet{}},
      [](const ParameterSet& p, const LinearModel& model) {
        return make_terminal_designer(TerminalKind::kNonsingular, p, model);
      }};
  return c;
}

}  // namespace smc::designer
