// Terminal surfaces: their exponent and formula.

#include <smc/core/terminal_surface.h>
#include <string>

namespace smc {

double TerminalSurface::exponent() const {
  return kind == TerminalKind::kTerminal ? static_cast<double>(q) / p : static_cast<double>(p) / q;
}

std::string TerminalSurface::formula() const {
  const std::string pq = std::to_string(p) + "/" + std::to_string(q);
  const std::string qp = std::to_string(q) + "/" + std::to_string(p);
  return kind == TerminalKind::kTerminal ? "s = v + beta sig(e)^(" + qp + ")"
                                         : "s = beta e + sig(v)^(" + pq + ")";
}

}  // namespace smc
