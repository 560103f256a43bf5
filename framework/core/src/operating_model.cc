#include <smc/core/linearize.h>
#include <smc/core/operating_model.h>

namespace smc {

OperatingModel operating_model(const Plant& plant, const std::optional<TrimSpec>& spec) {
  OperatingModel out;
  if (!spec) {
    out.point = plant.operating_point();
    out.model = plant.linear_model();
    return out;
  }
  out.trim = trim(plant, *spec);
  out.point = out.trim->point;
  out.model = linearize(plant, out.point.x, out.point.u);
  return out;
}

}  // namespace smc
