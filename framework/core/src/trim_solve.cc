#include "trim_solve.h"

#include <cmath>
#include <exception>
#include <unsupported/Eigen/LevenbergMarquardt>

namespace smc::trim_detail {
namespace {

constexpr double kRelativeTolerance = 1e-9;  // Of |f_i| against 1 + scale_i.
// The residual of a rejected trial point: finite, so that the solver's norms stay finite, and
// far above any residual it has accepted, so that it shrinks its step.
constexpr double kRejected = 1e150;

// g(w) = f(z(w)) for Eigen's solver.
struct Functor : Eigen::DenseFunctor<double> {
  Functor(Evaluator& evaluate, const Unknowns& unknowns)
      : DenseFunctor(static_cast<int>(unknowns.size()), static_cast<int>(unknowns.size())),
        evaluate_(evaluate),
        unknowns_(unknowns),
        z_(unknowns.base) {}

  int operator()(const InputType& w, ValueType& f) {
    unknowns_.full(w, z_);
    if (!evaluate_(z_, f)) f.setConstant(values(), kRejected);
    return 0;
  }

  // Returns the plant evaluations made (the solver adds them to its count), or -1 to stop the
  // search when a column cannot be differenced.
  int df(const InputType& w, JacobianType& jacobian) {
    const int before = evaluate_.count;
    InputType v = w;
    Eigen::VectorXd g0;
    bool have_g0 = false;
    for (Eigen::Index i = 0; i < w.size(); ++i) {
      const auto at = [&](double value, Eigen::VectorXd& g) {
        v(i) = value;
        unknowns_.full(v, z_);
        return evaluate_(z_, g);
      };
      const bool ok = difference(at, w(i), gp_, gm_, g0, have_g0, jacobian.col(i));
      v(i) = w(i);
      if (!ok) return -1;
    }
    return std::max(1, evaluate_.count - before);
  }

 private:
  Evaluator& evaluate_;
  const Unknowns& unknowns_;
  Eigen::VectorXd z_;
  Eigen::VectorXd gp_;
  Eigen::VectorXd gm_;
};

}  // namespace

Evaluator::Evaluator(const Plant& plant, double t) : plant_(plant), t_(t), n_(plant.num_states()) {}

bool Evaluator::operator()(const Eigen::VectorXd& z, Eigen::VectorXd& f) {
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
  if (track) {
    Eigen::Index row = 0;
    const double norm = f.cwiseAbs().maxCoeff(&row);
    if (!best_z || norm < best_norm) {
      best_norm = norm;
      best_row = row;
      best_z = z;
    }
  }
  return true;
}

bool Evaluator::reject(const Eigen::VectorXd& z, const std::string& what) {
  if (failures++ == 0) {
    first_failure = what;
    first_failure_z = z;
  }
  return false;
}

void Unknowns::full(const Eigen::VectorXd& w, Eigen::VectorXd& z) const {
  z = base;
  const double at = s_at(w);
  for (std::size_t k = 0; k < path.size(); ++k) {
    const auto e = static_cast<Eigen::Index>(k);
    z(path[k]) = at == 1.0 ? to(e) : from(e) + at * (to(e) - from(e));
  }
  for (std::size_t i = 0; i < free.size(); ++i) z(free[i]) = w(static_cast<Eigen::Index>(i));
}

Eigen::VectorXd Unknowns::unknowns(const Eigen::VectorXd& z) const {
  Eigen::VectorXd w(size());
  for (std::size_t i = 0; i < free.size(); ++i) w(static_cast<Eigen::Index>(i)) = z(free[i]);
  if (s_free) w(w.size() - 1) = s;
  return w;
}

Eigen::VectorXd search(Evaluator& evaluate, const Unknowns& unknowns, const Eigen::VectorXd& w0,
                       double factor, int max_evaluations) {
  Functor functor(evaluate, unknowns);
  Eigen::VectorXd w = w0;
  Eigen::LevenbergMarquardt<Functor> solver(functor);
  solver.setXtol(1e-15);
  solver.setFtol(1e-15);
  solver.setGtol(0.0);
  solver.setMaxfev(max_evaluations);
  solver.setFactor(factor);  // The bound on the first step, relative to the scaled start.
  solver.minimize(w);
  return w;
}

std::optional<Accepted> accept(Evaluator& evaluate, const Eigen::VectorXd& z) {
  Accepted a;
  a.z = z;
  if (!evaluate(z, a.residual)) return std::nullopt;
  const Eigen::Index states = a.residual.size();
  a.jacobian = Eigen::MatrixXd::Zero(states, z.size());
  Eigen::VectorXd point = z, gp, gm;
  bool have_f = true;
  for (Eigen::Index j = 0; j < z.size(); ++j) {
    const auto at = [&](double value, Eigen::VectorXd& g) {
      point(j) = value;
      return evaluate(point, g);
    };
    // A column the plant cannot be differenced in counts as zero: a tighter bound.
    if (!difference(at, z(j), gp, gm, a.residual, have_f, a.jacobian.col(j))) {
      a.jacobian.col(j).setZero();
    }
    point(j) = z(j);
  }
  const Eigen::VectorXd bound =
      kRelativeTolerance * (Eigen::VectorXd::Ones(states) + a.jacobian.cwiseAbs() * z.cwiseAbs());
  if ((a.residual.cwiseAbs().array() > bound.array()).any()) return std::nullopt;
  a.residual_norm = a.residual.cwiseAbs().maxCoeff();
  a.tolerance = bound.maxCoeff();
  return a;
}

}  // namespace smc::trim_detail
