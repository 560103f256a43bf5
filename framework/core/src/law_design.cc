#include <smc/base/error.h>
#include <smc/base/nearest.h>
#include <smc/core/law_design.h>

namespace smc {

const Eigen::MatrixXd& LawDesign::matrix(const std::string& name) const {
  std::vector<std::string> names;
  for (const LawMatrix& m : matrices) {
    if (m.name == name) return m.value;
    names.push_back(m.name);
  }
  throw InvalidArgument("the reaching law computed no matrix '" + name + "'" +
                        did_you_mean(name, names) + "; it has: " + join(names));
}

double LawDesign::scalar(const std::string& name) const {
  std::vector<std::string> names;
  for (const auto& [key, value] : scalars) {
    if (key == name) return value;
    names.push_back(key);
  }
  throw InvalidArgument("the reaching law computed no scalar '" + name + "'" +
                        did_you_mean(name, names) + "; it has: " + join(names));
}

}  // namespace smc
