#include "compose/registry.h"

#include <smc/designers/lqr.h>
#include <smc/designers/pole_placement.h>
#include <smc/nearest.h>

namespace smc::compose {

namespace {

Eigen::MatrixXd lqr_weight(const Section& s, const LinearModel& model) {
  const Eigen::Index n = model.num_states();
  if (s.has("Q") && s.has("diag")) {
    throw s.error("diag", "give either Q or diag, not both");
  }
  if (s.has("diag")) {
    const Eigen::VectorXd d = s.vector("diag");
    if (d.size() != n) {
      throw s.error("diag", "must have " + std::to_string(n) + " entries (one per state: " +
                                join(model.state_names) + "), got " + std::to_string(d.size()));
    }
    return d.asDiagonal();
  }
  if (!s.has("Q")) return Eigen::MatrixXd::Identity(n, n);
  const toml::node& q = s.node("Q");
  if (q.is_string()) {
    const std::string word = s.string("Q");
    if (word != "identity") {
      throw s.error("Q", "the only named weight is \"identity\"; give a matrix or diag = [..]");
    }
    return Eigen::MatrixXd::Identity(n, n);
  }
  if (q.is_number()) {
    return s.number("Q") * Eigen::MatrixXd::Identity(n, n);
  }
  const Eigen::MatrixXd Q = s.matrix("Q");
  if (Q.rows() != n || Q.cols() != n) {
    throw s.error("Q", "must be " + std::to_string(n) + "x" + std::to_string(n) +
                           " (the plant has " + std::to_string(n) + " states), got " +
                           std::to_string(Q.rows()) + "x" + std::to_string(Q.cols()));
  }
  return Q;
}

// poles = [-1.0, [-2.0, 3.0]]: a number is a real pole, [re, im] the pair re ± j·im.
Eigen::VectorXcd pole_list(const Section& s) {
  const toml::node& node = s.node("poles");
  const toml::array* list = node.as_array();
  if (list == nullptr || list->empty()) {
    throw s.error("poles", "must be a non-empty array of real poles and [re, im] pairs");
  }
  std::vector<std::complex<double>> poles;
  for (const toml::node& item : *list) {
    if (item.is_number()) {
      poles.emplace_back(*item.value<double>(), 0.0);
      continue;
    }
    const toml::array* pair = item.as_array();
    if (pair == nullptr || pair->size() != 2 || !(*pair)[0].is_number() ||
        !(*pair)[1].is_number()) {
      throw ConfigError(location_of(item, s.location("poles").source).str() + ": " + s.name() +
                        ".poles: each entry is a number (real pole) or "
                        "[re, im] (the pair re ± j·im)");
    }
    const double re = *(*pair)[0].value<double>();
    const double im = *(*pair)[1].value<double>();
    poles.emplace_back(re, im);
    if (im != 0.0) poles.emplace_back(re, -im);
  }
  Eigen::VectorXcd out(static_cast<Eigen::Index>(poles.size()));
  for (std::size_t i = 0; i < poles.size(); ++i) out(static_cast<Eigen::Index>(i)) = poles[i];
  return out;
}

}  // namespace

const std::map<std::string, DesignerEntry>& designer_registry() {
  static const std::map<std::string, DesignerEntry> registry = {
      {
          "lqr",
          {"LQR sliding surface of the paper's Eqs. 10'-14 (Q = identity, a number, a matrix or "
           "diag)",
           {"Q", "diag"},
           [](const Section& s, const LinearModel& model) -> std::unique_ptr<SurfaceDesigner> {
             const Eigen::MatrixXd Q = lqr_weight(s, model);
             try {
               return std::make_unique<LqrDesigner>(Q);
             } catch (const InvalidArgument& e) {
               throw s.error(s.has("diag") ? "diag" : "Q", e.what());
             }
           }},
      },
      {"pole_placement",
       {"Places the n - m sliding poles (poles = [real, [re, im], ...])",
        {"poles"},
        [](const Section& s, const LinearModel& model) -> std::unique_ptr<SurfaceDesigner> {
          const Eigen::VectorXcd poles = pole_list(s);
          const Eigen::Index want = model.num_states() - model.num_inputs();
          if (poles.size() != want) {
            throw s.error("poles", "must give n - m = " + std::to_string(want) +
                                       " sliding poles (a [re, im] entry counts as two), got " +
                                       std::to_string(poles.size()));
          }
          try {
            return std::make_unique<PolePlacementDesigner>(poles);
          } catch (const InvalidArgument& e) {
            throw s.error("poles", e.what());
          }
        }}},
  };
  return registry;
}

const std::map<std::string, std::string>& reaching_law_registry() {
  static const std::map<std::string, std::string> registry = {
      {"unit_vector",
       "Ryan-Corless unit vector u = L x + rho N x / (|M x| + delta) (Eqs. 15-20, 23)"},
  };
  return registry;
}

const std::map<std::string, std::string>& smoothing_registry() {
  static const std::map<std::string, std::string> registry = {
      {"none", "the exact discontinuous unit vector (delta = 0)"},
      {"unit_vector_delta", "v / (|v| + delta), the paper's Eq. 23"},
  };
  return registry;
}

std::unique_ptr<SurfaceDesigner> make_designer(const Section& surface, const LinearModel& model) {
  const std::string name = surface.string_or("designer", "lqr");
  const auto& registry = designer_registry();
  const auto it = registry.find(name);
  if (it == registry.end()) {
    throw surface.error("designer", "unknown designer '" + name + "'" +
                                        did_you_mean(name, names_of(registry)) +
                                        "; available: " + join(names_of(registry)));
  }
  std::vector<std::string> allowed = {"designer"};
  allowed.insert(allowed.end(), it->second.keys.begin(), it->second.keys.end());
  surface.allow_only(allowed);
  return it->second.make(surface, model);
}

}  // namespace smc::compose
