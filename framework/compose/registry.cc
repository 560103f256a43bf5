#include "compose/registry.h"

#include <smc/designers/lqr.h>
#include <smc/designers/pole_placement.h>
#include <smc/error.h>
#include <smc/format.h>
#include <smc/nearest.h>
#include <Eigen/Eigenvalues>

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

Eigen::VectorXd per_channel(const Section& section, const std::string& key, Eigen::Index m) {
  const Eigen::VectorXd v = section.node(key).is_number()
                                ? Eigen::VectorXd::Constant(m, section.number(key))
                                : section.vector(key);
  section.check_magnitude(key, v);
  if (v.size() != m) {
    throw section.error(key, "must be a number or " + std::to_string(m) +
                                 " numbers, one per sliding variable; got " +
                                 std::to_string(v.size()));
  }
  return v;
}

namespace {

// Builds the law once to check its values (errors located at `key`), then returns the factory.
LawFactory checked(const Section& s, const std::string& key, LawFactory make) {
  try {
    (void)make();
  } catch (const InvalidArgument& e) {
    throw s.error(key, e.what());
  } catch (const DesignError& e) {
    throw s.error(key, e.what());
  }
  return make;
}

}  // namespace

Eigen::MatrixXd lambda3_star(const Section& reaching, const LinearModel& model) {
  const Eigen::Index m = model.num_inputs();
  const Eigen::MatrixXd given = reaching.matrix("lambda");
  Eigen::MatrixXd lambda;
  if (given.cols() == 1) {
    if (given.rows() != m) {
      throw reaching.error("lambda",
                           "must have " + std::to_string(m) + " entries, one per input (" +
                               join(model.input_names) + "), or be a " + std::to_string(m) + "x" +
                               std::to_string(m) + " matrix; got " + std::to_string(given.rows()));
    }
    lambda = given.col(0).asDiagonal();
  } else {
    if (given.rows() != m || given.cols() != m) {
      throw reaching.error("lambda", "must be " + std::to_string(m) + "x" + std::to_string(m) +
                                         ", got " + std::to_string(given.rows()) + "x" +
                                         std::to_string(given.cols()));
    }
    lambda = given;
  }
  reaching.check_magnitude("lambda", lambda);
  const Eigen::VectorXcd eig = lambda.eigenvalues();
  if (eig.real().maxCoeff() >= 0.0) {
    throw reaching.error("lambda",
                         "Λ3* must be Hurwitz (every eigenvalue with a negative real part) for "
                         "the sliding mode to be reached; its eigenvalues are " +
                             format_complex_list(eig) + ". Use e.g. lambda = [-3.0, -3.0]");
  }
  return lambda;
}

const std::map<std::string, ReachingLawEntry>& reaching_law_registry() {
  static const std::map<std::string, ReachingLawEntry> registry = {
      {"unit_vector",
       {"Ryan-Corless unit vector, s' = Lambda3* s - rho P1 s / (|P1 s| + delta) (Eqs. 15-23)",
        {"lambda", "rho"},
        [](const Section& s, Eigen::Index m) -> LawFactory {
          const Eigen::MatrixXd lambda = s.matrix("lambda");  // Checked by lambda3_star().
          const double rho = s.number("rho");
          if (rho < 0.0) throw s.error("rho", "must be >= 0 (0 keeps the linear part only)");
          (void)m;
          const Eigen::MatrixXd l3 =
              lambda.cols() == 1 ? Eigen::MatrixXd(lambda.col(0).asDiagonal()) : lambda;
          return checked(s, "lambda", [l3, rho] { return make_unit_vector_reaching(l3, rho); });
        }}},
      {"constant_rate",
       {"s' = -k sgn s",
        {"k"},
        [](const Section& s, Eigen::Index m) -> LawFactory {
          const Eigen::VectorXd k = per_channel(s, "k", m);
          return checked(s, "k", [k] { return make_constant_rate_reaching(k); });
        }}},
      {"exponential",
       {"s' = -k sgn s - q s",
        {"k", "q"},
        [](const Section& s, Eigen::Index m) -> LawFactory {
          const Eigen::VectorXd k = per_channel(s, "k", m);
          const Eigen::VectorXd q = per_channel(s, "q", m);
          if ((q.array() <= 0.0).any()) throw s.error("q", "must be > 0 in every channel");
          return checked(s, "k", [k, q] { return make_exponential_reaching(k, q); });
        }}},
      {"power_rate",
       {"s' = -k |s|^alpha sgn s, 0 < alpha < 1",
        {"k", "alpha"},
        [](const Section& s, Eigen::Index m) -> LawFactory {
          const Eigen::VectorXd k = per_channel(s, "k", m);
          const double alpha = s.number("alpha");
          s.check_magnitude("alpha", alpha);
          if (!(alpha > 0.0 && alpha < 1.0)) {
            throw s.error("alpha", "must lie in (0, 1) for finite-time reaching, e.g. 0.5");
          }
          return checked(s, "k", [k, alpha] { return make_power_rate_reaching(k, alpha); });
        }}},
      {"super_twisting",
       {"s' = -k1 |s|^(1/2) sgn s + w, w' = -k2 sgn s (w sampled with the controller)",
        {"k1", "k2"},
        [](const Section& s, Eigen::Index m) -> LawFactory {
          const Eigen::VectorXd k1 = per_channel(s, "k1", m);
          const Eigen::VectorXd k2 = per_channel(s, "k2", m);
          if ((k2.array() <= 0.0).any()) throw s.error("k2", "must be > 0 in every channel");
          return checked(s, "k1", [k1, k2] { return make_super_twisting_reaching(k1, k2); });
        }}},
  };
  return registry;
}

const std::map<std::string, SmoothingEntry>& smoothing_registry() {
  static const std::map<std::string, SmoothingEntry> registry = {
      {"none",
       {"the exact discontinuous primitives v/|v| and sgn v", false, true,
        [](double) { return make_no_smoothing(); }}},
      {"unit_vector_delta",
       {"v / (|v| + delta), the paper's Eq. 23 (delta >= 0)", true, true,
        [](double w) { return make_unit_vector_delta(w); }}},
      {"saturation",
       {"boundary layer: v / max(|v|, delta), sat(v / delta) (delta > 0)", true, false,
        [](double w) { return make_saturation(w); }}},
      {"tanh",
       {"tanh(|v| / delta) v / |v|, tanh(v / delta) (delta > 0)", true, false,
        [](double w) { return make_tanh(w); }}},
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
