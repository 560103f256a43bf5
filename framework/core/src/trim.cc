#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/base/nearest.h>
#include <smc/core/trim.h>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <unsupported/Eigen/LevenbergMarquardt>

namespace smc {
namespace {

constexpr double kRelativeTolerance = 1e-9;  // Of |f_i| against 1 + scale_i.
constexpr int kMaxEvaluations = 5000;        // Plant evaluations, differences included.
// The residual of a rejected trial point: finite, so that the solver's norms stay finite, and
// far above any residual it has accepted, so that it shrinks its step.
constexpr double kRejected = 1e150;

// f(t, z) with z = (x, u), counting evaluations, catching what the plant throws and keeping
// the point of the smallest max |f_i| seen.
class Evaluator {
 public:
  Evaluator(const Plant& plant, double t) : plant_(plant), t_(t), n_(plant.num_states()) {}

  // False when the plant throws or returns a non-finite value; f is then unspecified.
  bool operator()(const Eigen::VectorXd& z, Eigen::VectorXd& f) {
    ++count;
    f.setZero(n_);
    try {
      plant_.derivatives(t_, z.head(n_), z.tail(z.size() - n_), f);
    } catch (const std::exception& e) {
      return reject(z, e.what());
    } catch (...) {
      return reject(z, "an exception that is not a std::exception");
    }
    if (!f.allFinite()) return reject(z, "a non-finite derivative");
    Eigen::Index row = 0;
    const double norm = f.cwiseAbs().maxCoeff(&row);
    if (!best_z || norm < best_norm) {
      best_norm = norm;
      best_row = row;
      best_z = z;
    }
    return true;
  }

  // Column j of ∂f/∂z at z: central differences with linearize()'s step, or one-sided from
  // the side where the plant is defined (then f0 = f(z) is evaluated unless have_f0). False
  // when neither side is, or the column is not finite.
  bool column(Eigen::VectorXd& z, Eigen::VectorXd& f0, bool& have_f0, Eigen::Index j,
              Eigen::Ref<Eigen::VectorXd> out) {
    const double z0 = z(j);
    const double h =
        std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(z0));
    z(j) = z0 + h;
    const bool plus = (*this)(z, fp_);
    z(j) = z0 - h;
    const bool minus = (*this)(z, fm_);
    z(j) = z0;
    if (plus && minus) {
      out = (fp_ - fm_) / (2.0 * h);
    } else if (plus || minus) {
      if (!have_f0 && !(have_f0 = (*this)(z, f0))) return false;
      out = plus ? Eigen::VectorXd((fp_ - f0) / h) : Eigen::VectorXd((f0 - fm_) / h);
    } else {
      return false;
    }
    return out.allFinite();
  }

  int count = 0;
  double best_norm = 0.0;
  Eigen::Index best_row = 0;
  std::optional<Eigen::VectorXd> best_z;
  int failures = 0;           // Trial points where the plant threw or was not finite.
  std::string first_failure;  // What went wrong at the first of them, and where.
  Eigen::VectorXd first_failure_z;

 private:
  bool reject(const Eigen::VectorXd& z, const std::string& what) {
    if (failures++ == 0) {
      first_failure = what;
      first_failure_z = z;
    }
    return false;
  }

  const Plant& plant_;
  double t_;
  Eigen::Index n_;
  Eigen::VectorXd fp_;
  Eigen::VectorXd fm_;
};

// The residual of the free unknowns w, the fixed values held in base.
struct TrimFunctor : Eigen::DenseFunctor<double> {
  TrimFunctor(Evaluator& evaluate, Eigen::VectorXd base, std::vector<Eigen::Index> free)
      : DenseFunctor(static_cast<int>(free.size()), static_cast<int>(free.size())),
        evaluate_(evaluate),
        z_(std::move(base)),
        free_(std::move(free)) {}

  const Eigen::VectorXd& full(const InputType& w) {
    for (std::size_t i = 0; i < free_.size(); ++i) z_(free_[i]) = w(static_cast<Eigen::Index>(i));
    return z_;
  }

  int operator()(const InputType& w, ValueType& f) {
    if (!evaluate_(full(w), f)) f.setConstant(values(), kRejected);
    return 0;
  }

  // Returns the plant evaluations made (the solver adds them to its count), or -1 to stop the
  // search when a column cannot be differenced.
  int df(const InputType& w, JacobianType& jacobian) {
    const int before = evaluate_.count;
    full(w);
    Eigen::VectorXd f0;
    bool have_f0 = false;
    for (std::size_t i = 0; i < free_.size(); ++i) {
      if (!evaluate_.column(z_, f0, have_f0, free_[i],
                            jacobian.col(static_cast<Eigen::Index>(i)))) {
        return -1;
      }
    }
    return std::max(1, evaluate_.count - before);
  }

 private:
  Evaluator& evaluate_;
  Eigen::VectorXd z_;
  std::vector<Eigen::Index> free_;
};

std::string describe(const std::vector<std::string>& names, const Eigen::VectorXd& z) {
  std::vector<std::string> items;
  for (Eigen::Index j = 0; j < z.size(); ++j) {
    items.push_back(names[static_cast<std::size_t>(j)] + " = " + format_number(z(j)));
  }
  return join(items);
}

std::string limits_text(double lo, double hi) {
  return "[" + format_number(lo) + ", " + format_number(hi) + "]";
}

}  // namespace

TrimResult trim(const Plant& plant, const TrimSpec& spec, double t) {
  if (!plant.configured()) {
    throw InvalidArgument("trim: the plant is not configured; call configure() first");
  }
  const PlantInfo info = plant.info();
  const std::string where = "trim of plant '" + info.name + "'";
  if (!std::isfinite(t)) throw InvalidArgument(where + ": the time t is not finite");
  const auto n = static_cast<Eigen::Index>(info.state_names.size());
  const auto m = static_cast<Eigen::Index>(info.input_names.size());
  std::vector<std::string> names = info.state_names;
  names.insert(names.end(), info.input_names.begin(), info.input_names.end());

  // Names, duplicates and values.
  std::vector<int> role(names.size(), 0);  // 0 free, 1 fixed, 2 start.
  OperatingPoint op = plant.operating_point();
  Eigen::VectorXd z(n + m);
  z << op.x, op.u;
  const auto take = [&](const std::vector<std::pair<std::string, double>>& entries, int as,
                        const std::string& list) {
    for (const auto& [name, value] : entries) {
      const auto found = position_of(names, name);
      if (!found) {
        throw InvalidArgument(where + ": " + list + " name '" + name +
                              "' is neither a state nor an input" + did_you_mean(name, names) +
                              "; the states are: " + join(info.state_names) +
                              "; the inputs are: " + join(info.input_names));
      }
      const std::size_t j = *found;
      if (role[j] == as) {
        throw InvalidArgument(where + ": '" + name + "' is given twice in " + list +
                              "; give it once");
      }
      if (role[j] != 0) {
        throw InvalidArgument(where + ": '" + name +
                              "' is both fixed and in start; a fixed value is not a guess: give "
                              "it in one of them");
      }
      if (!std::isfinite(value)) {
        throw InvalidArgument(where + ": " + list + " value of '" + name + "' is not finite");
      }
      role[j] = as;
      z(static_cast<Eigen::Index>(j)) = value;
    }
  };
  take(spec.fixed, 1, "fixed");
  take(spec.start, 2, "start");

  // Count: n equations, so n unknowns.
  const auto fixed = static_cast<Eigen::Index>(spec.fixed.size());
  if (fixed != m) {
    const Eigen::Index diff = fixed < m ? m - fixed : fixed - m;
    throw InvalidArgument(
        "trim fixes " + std::to_string(fixed) + " of " + std::to_string(n + m) +
        " unknowns, leaving " + std::to_string(n + m - fixed) + " for " + plural(n, "equation") +
        ": a trim of plant '" + info.name + "' has " + plural(n, "equation") +
        " f(x, u) = 0 (one per state), so it must fix exactly " + std::to_string(m) + " of the " +
        std::to_string(n + m) + " states and inputs (" +
        (fixed < m ? "fix " + std::to_string(diff) + " more" : "free " + std::to_string(diff)) +
        ")");
  }

  // Fixed inputs within the limits.
  const double inf = std::numeric_limits<double>::infinity();
  const auto lower = [&](Eigen::Index i) {
    return info.input_min.empty() ? -inf : info.input_min[static_cast<std::size_t>(i)];
  };
  const auto upper = [&](Eigen::Index i) {
    return info.input_max.empty() ? inf : info.input_max[static_cast<std::size_t>(i)];
  };
  for (Eigen::Index i = 0; i < m; ++i) {
    const double u = z(n + i);
    if (role[static_cast<std::size_t>(n + i)] == 1 && (u < lower(i) || u > upper(i))) {
      throw InvalidArgument(
          where + ": fixed input '" + info.input_names[static_cast<std::size_t>(i)] +
          "' = " + format_number(u) + " is outside its limits " + limits_text(lower(i), upper(i)));
    }
  }

  std::vector<Eigen::Index> free;
  TrimResult result;
  for (Eigen::Index j = 0; j < n + m; ++j) {
    if (role[static_cast<std::size_t>(j)] != 1) {
      free.push_back(j);
      result.free.push_back(names[static_cast<std::size_t>(j)]);
    }
  }
  std::vector<std::string> fixed_items;
  for (const auto& [name, value] : spec.fixed)
    fixed_items.push_back(name + " = " + format_number(value));
  const std::string hint =
      "; give [plant.trim.start] guesses closer to the equilibrium, or check "
      "that the fixed values (" +
      join(fixed_items) + ") are reachable";

  Evaluator evaluate(plant, t);
  Eigen::VectorXd f(n);
  if (!evaluate(z, f)) {
    throw DesignError(where +
                      ": no equilibrium was found: the plant's derivatives fail at the "
                      "start point (" +
                      describe(names, z) + "): " + evaluate.first_failure + hint);
  }

  // Levenberg-Marquardt on the free unknowns.
  Eigen::VectorXd w(n);
  for (Eigen::Index i = 0; i < n; ++i) w(i) = z(free[static_cast<std::size_t>(i)]);
  TrimFunctor functor(evaluate, z, free);
  const Eigen::VectorXd w0 = w;
  const auto solve = [&](double factor) {
    w = w0;
    Eigen::LevenbergMarquardt<TrimFunctor> solver(functor);
    solver.setXtol(1e-15);
    solver.setFtol(1e-15);
    solver.setGtol(0.0);
    solver.setMaxfev(kMaxEvaluations);
    solver.setFactor(factor);  // The bound on the first step, relative to the scaled start.
    solver.minimize(w);
  };

  // Acceptance: every |f_i| within 1e-9 (1 + Σ_j |J_ij| |z_j|) over all of z.
  const auto accept = [&](Eigen::VectorXd point) -> bool {
    Eigen::VectorXd fz(n);
    if (!evaluate(point, fz)) return false;
    Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(n, n + m);
    bool have_f = true;
    for (Eigen::Index j = 0; j < n + m; ++j) {
      // A column the plant cannot be differenced in counts as zero: a tighter bound.
      if (!evaluate.column(point, fz, have_f, j, jacobian.col(j))) jacobian.col(j).setZero();
    }
    const Eigen::VectorXd bound =
        kRelativeTolerance * (Eigen::VectorXd::Ones(n) + jacobian.cwiseAbs() * point.cwiseAbs());
    if ((fz.cwiseAbs().array() > bound.array()).any()) return false;
    result.point = {point.head(n), point.tail(m)};
    result.residual = fz;
    result.residual_norm = fz.cwiseAbs().maxCoeff();
    result.tolerance = bound.maxCoeff();
    return true;
  };
  // MINPACK's first step (factor 100) can land where an input saturates and f is flat: then
  // start again with shorter first steps.
  bool found = false;
  for (const double factor : {100.0, 1.0, 0.01}) {
    solve(factor);
    const Eigen::VectorXd final_z = functor.full(w);
    const std::optional<Eigen::VectorXd> best = evaluate.best_z;
    found = accept(final_z) || (best && *best != final_z && accept(*best));
    if (found) break;
  }
  if (!found) {
    std::string message = where +
                          ": no equilibrium was found: the smallest residual reached is "
                          "max |f_i| = " +
                          format_number(evaluate.best_norm) + " (the equation of state '" +
                          info.state_names[static_cast<std::size_t>(evaluate.best_row)] + "') at " +
                          describe(names, *evaluate.best_z) + ", after " +
                          plural(evaluate.count, "evaluation") + " of the plant";
    // A free input at or past a limit, where the plant clamps it, leaves f flat in it: the
    // equilibrium then most likely needs more than the actuator gives.
    for (Eigen::Index i = 0; i < m; ++i) {
      const double u = (*evaluate.best_z)(n + i);
      if (role[static_cast<std::size_t>(n + i)] != 1 && (u <= lower(i) || u >= upper(i))) {
        message += "; input '" + info.input_names[static_cast<std::size_t>(i)] +
                   "' = " + format_number(u) + " is at or beyond its limits " +
                   limits_text(lower(i), upper(i)) +
                   " there, where the plant clamps it: the equilibrium likely needs more than "
                   "the actuator can give";
      }
    }
    if (evaluate.failures > 0) {
      message += "; the plant's derivatives failed at " + plural(evaluate.failures, "trial point") +
                 " (first: " + evaluate.first_failure + " at " +
                 describe(names, evaluate.first_failure_z) + ")";
    }
    throw DesignError(message + hint);
  }
  result.iterations = evaluate.count;

  // Free inputs within the limits.
  for (Eigen::Index i = 0; i < m; ++i) {
    const double u = result.point.u(i);
    if (u < lower(i) || u > upper(i)) {
      const auto k = static_cast<std::size_t>(i);
      const std::string unit =
          info.input_units.empty() || info.input_units[k] == "-" ? "" : " " + info.input_units[k];
      throw DesignError(where + ": the equilibrium needs input '" + info.input_names[k] +
                        "' = " + format_number(u) + unit + ", outside its limits " +
                        limits_text(lower(i), upper(i)) +
                        ": more than the actuator can give; fix other values or widen the limits");
    }
  }
  return result;
}

}  // namespace smc
