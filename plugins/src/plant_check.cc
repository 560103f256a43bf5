#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/linearize.h>
#include <smc/isolated.h>
#include <smc/plant_check.h>
#include <smc/plugin_loader.h>
#include <cmath>
#include <random>
#include <sstream>

namespace smc {

namespace {

using Level = PlantCheckItem::Level;

std::string num(double v) {
  return format_number(v, 3);
}

const char* kind_name(PluginError::Kind kind) {
  switch (kind) {
    case PluginError::Kind::kNotFound:
      return "not found";
    case PluginError::Kind::kNotALibrary:
      return "not a shared library";
    case PluginError::Kind::kLoadFailed:
      return "load failed";
    case PluginError::Kind::kNotAPlugin:
      return "not an smc plugin";
    case PluginError::Kind::kAbiMismatch:
      return "ABI mismatch";
    default:
      return "invalid plant";
  }
}

class Checker {
 public:
  explicit Checker(PlantCheckReport& report) : report_(report) {}
  void pass(const std::string& check, const std::string& detail) {
    report_.items.push_back({Level::kPass, check, detail});
  }
  void warn(const std::string& check, const std::string& detail) {
    report_.items.push_back({Level::kWarning, check, detail});
  }
  void fail(const std::string& check, const std::string& detail) {
    report_.items.push_back({Level::kFailure, check, detail});
  }

 private:
  PlantCheckReport& report_;
};

// Largest |M1 − M2| entry, named by row and column labels.
std::string worst_entry(const Eigen::MatrixXd& D, const std::vector<std::string>& rows,
                        const std::vector<std::string>& cols, double& value) {
  Eigen::Index i = 0;
  Eigen::Index j = 0;
  value = D.cwiseAbs().maxCoeff(&i, &j);
  return "(" + rows[static_cast<std::size_t>(i)] + ", " + cols[static_cast<std::size_t>(j)] + ")";
}

// One RK4 step through derivatives(), the simulator's operations in its order.
Eigen::VectorXd rk4_through_derivatives(const Plant& plant, double t0, double t1,
                                        const Eigen::VectorXd& u, Eigen::VectorXd x) {
  const Eigen::Index n = x.size();
  const double h = t1 - t0;
  const double hh = 0.5 * h;
  Eigen::VectorXd k1(n), k2(n), k3(n), k4(n), tmp(n);
  plant.derivatives(t0, x, u, k1);
  for (Eigen::Index i = 0; i < n; ++i) tmp(i) = x(i) + hh * k1(i);
  plant.derivatives(t0 + hh, tmp, u, k2);
  for (Eigen::Index i = 0; i < n; ++i) tmp(i) = x(i) + hh * k2(i);
  plant.derivatives(t0 + hh, tmp, u, k3);
  for (Eigen::Index i = 0; i < n; ++i) tmp(i) = x(i) + h * k3(i);
  plant.derivatives(t1, tmp, u, k4);
  const double h6 = h / 6.0;
  for (Eigen::Index i = 0; i < n; ++i) x(i) += h6 * (k1(i) + 2.0 * k2(i) + 2.0 * k3(i) + k4(i));
  return x;
}

// A plant's own RK4 step (do_rk4_step) against the step through its derivatives, at points
// near the operating point and steps from 1e-4 to 0.1: agreement to rounding (1e-12 relative)
// passes, anything more fails.
void check_rk4_step(const Plant& plant, const OperatingPoint& op, Checker& c) {
  std::mt19937 rng(54321);
  std::normal_distribution<double> normal;
  const Eigen::Index n = plant.num_states();
  const Eigen::Index m = plant.num_inputs();
  Eigen::VectorXd x(n), u(m), own(n);
  double worst = 0.0;
  try {
    for (int k = 0; k < 16; ++k) {
      for (Eigen::Index i = 0; i < n; ++i)
        x(i) = op.x(i) + 0.01 * std::max(1.0, std::abs(op.x(i))) * normal(rng);
      for (Eigen::Index j = 0; j < m; ++j)
        u(j) = op.u(j) + 0.01 * std::max(1.0, std::abs(op.u(j))) * normal(rng);
      const double t0 = 0.1 * k;
      const double t1 = t0 + std::pow(10.0, -1.0 - (k % 4));
      own = x;
      if (!plant.rk4_step(t0, t1, u, own)) {
        c.pass("rk4 step", "none of its own: the simulator steps through derivatives");
        return;
      }
      const Eigen::VectorXd via = rk4_through_derivatives(plant, t0, t1, u, x);
      const double scale = 1.0 + via.cwiseAbs().maxCoeff();
      worst = std::max(worst, (own - via).cwiseAbs().maxCoeff() / scale);
      if (!own.allFinite() || !(worst <= 1e-12)) {
        c.fail("rk4 step", "the plant's own RK4 step differs from RK4 through its derivatives by " +
                               num(worst) +
                               " (relative); it must compute the classic RK4 step of "
                               "do_derivatives (use SMC_PLANT_RK4_STEP)");
        return;
      }
    }
  } catch (const std::exception& e) {
    c.fail("rk4 step", e.what());
    return;
  }
  if (worst == 0.0) {
    c.pass("rk4 step", "its own RK4 step gives the bits of RK4 through derivatives at 16 points");
  } else {
    c.pass("rk4 step",
           "its own RK4 step agrees with RK4 through derivatives at 16 points "
           "(largest relative difference " +
               num(worst) + ")");
  }
}

}  // namespace

bool PlantCheckReport::passed() const {
  for (const auto& item : items) {
    if (item.level == Level::kFailure) return false;
  }
  return true;
}

PlantCheckReport check_plant(const Plant& plant) {
  PlantCheckReport report;
  Checker c(report);
  if (!plant.configured()) {
    c.fail("configure", "the plant is not configured: call configure() first");
    return report;
  }
  PlantInfo info;
  try {
    info = plant.info();
    report.plant = info.name;
    c.pass("metadata", plural(static_cast<long long>(info.state_names.size()), "state") + ", " +
                           plural(static_cast<long long>(info.input_names.size()), "input") +
                           ", names unique and non-empty");
  } catch (const std::exception& e) {
    c.fail("metadata", e.what());
    return report;
  }
  const Eigen::Index n = plant.num_states();
  const Eigen::Index m = plant.num_inputs();
  LinearModel model;
  try {
    model = plant.linear_model();
    if (!model.A.allFinite() || !model.B.allFinite()) {
      c.fail("linear model", "A or B has non-finite entries; return finite matrices");
      return report;
    }
    c.pass("linear model", "A " + std::to_string(n) + "x" + std::to_string(n) + ", B " +
                               std::to_string(n) + "x" + std::to_string(m) + ", finite");
  } catch (const std::exception& e) {
    c.fail("linear model", e.what());
    return report;
  }
  OperatingPoint op;
  try {
    op = plant.operating_point();
  } catch (const std::exception& e) {
    c.fail("operating point", e.what());
    return report;
  }
  Eigen::VectorXd f(n);
  try {
    plant.derivatives(0.0, op.x, op.u, f);
  } catch (const std::exception& e) {
    c.fail("derivatives", std::string("throws at the operating point: ") + e.what());
    return report;
  }
  if (!f.allFinite()) {
    c.fail("derivatives",
           "non-finite at the operating point; derivatives must return finite "
           "values for finite arguments");
    return report;
  }
  const double scale = 1.0 + model.A.cwiseAbs().maxCoeff() * op.x.cwiseAbs().maxCoeff() +
                       model.B.cwiseAbs().maxCoeff() * op.u.cwiseAbs().maxCoeff();
  if (f.cwiseAbs().maxCoeff() > 1e-8 * scale) {
    c.warn("operating point", "f(x0, u0) is not zero (max |f| = " + num(f.cwiseAbs().maxCoeff()) +
                                  "): the operating point is not an equilibrium, so the linear "
                                  "model describes a moving point; override do_operating_point "
                                  "with a trim point");
  } else {
    c.pass("operating point", "an equilibrium: f(x0, u0) = 0");
  }
  // Near the operating point: finite, and the same result for the same arguments.
  std::mt19937 rng(12345);
  std::normal_distribution<double> normal;
  Eigen::VectorXd x(n), u(m), f1(n), f2(n);
  bool finite = true;
  bool deterministic = true;
  std::string where;
  for (int k = 0; k < 32 && finite && deterministic; ++k) {
    for (Eigen::Index i = 0; i < n; ++i)
      x(i) = op.x(i) + 0.01 * std::max(1.0, std::abs(op.x(i))) * normal(rng);
    for (Eigen::Index j = 0; j < m; ++j)
      u(j) = op.u(j) + 0.01 * std::max(1.0, std::abs(op.u(j))) * normal(rng);
    try {
      plant.derivatives(0.1 * k, x, u, f1);
      plant.derivatives(0.1 * k, x, u, f2);
    } catch (const std::exception& e) {
      c.fail("derivatives", std::string("throws near the operating point: ") + e.what());
      return report;
    }
    finite = f1.allFinite();
    deterministic = (f1.array() == f2.array()).all();
  }
  if (!finite) {
    c.fail("derivatives", "non-finite near the operating point; return finite values");
    return report;
  }
  if (!deterministic) {
    c.fail("derivatives",
           "two calls with the same arguments differ: derivatives must depend "
           "on (t, x, u) only and keep no state");
    return report;
  }
  c.pass("derivatives", "finite and deterministic at 32 points near the operating point");
  check_rk4_step(plant, op, c);
  // The linear model against the linearized derivatives.
  try {
    const LinearModel numeric = linearize(plant, op.x, op.u);
    const double tol_a = 1e-5 * std::max(1.0, model.A.cwiseAbs().maxCoeff());
    const double tol_b = 1e-5 * std::max(1.0, model.B.cwiseAbs().maxCoeff());
    double da = 0.0;
    double db = 0.0;
    const std::string wa = worst_entry(model.A - numeric.A, info.state_names, info.state_names, da);
    const std::string wb = worst_entry(model.B - numeric.B, info.state_names, info.input_names, db);
    if ((da > tol_a || db > tol_b) && info.linear_model_is_jacobian) {
      c.fail(
          "linear model vs derivatives",
          (da > tol_a ? "A" + wa + " is off by " + num(da) : "B" + wb + " is off by " + num(db)) +
              " from the linearized derivatives, and the plant says its linear model is the "
              "exact Jacobian (PlantInfo::linear_model_is_jacobian); make it the Jacobian of "
              "derivatives at the operating point, or set that flag false for a nominal model");
    } else if (da > tol_a || db > tol_b) {
      c.warn("linear model vs derivatives",
             "the nominal model differs from the linearized derivatives by up to " + num(da) +
                 " in A" + (da > tol_a ? wa : std::string()) + " and " + num(db) + " in B" +
                 (db > tol_b ? wb : std::string()) +
                 ": normal for a nominal model that leaves effects out on purpose; the design "
                 "uses the nominal model, the simulation the derivatives");
    } else {
      c.pass("linear model vs derivatives",
             "A and B agree with the central-difference Jacobian (max differences " + num(da) +
                 ", " + num(db) + ")");
    }
  } catch (const std::exception& e) {
    c.fail("linear model vs derivatives", e.what());
  }
  // Actual inputs.
  try {
    Eigen::VectorXd actual(m);
    plant.actual_inputs(op.x, op.u, actual);
    bool within = actual.allFinite();
    for (Eigen::Index j = 0; j < m && within; ++j) {
      if (!info.input_min.empty() && actual(j) < info.input_min[static_cast<std::size_t>(j)])
        within = false;
      if (!info.input_max.empty() && actual(j) > info.input_max[static_cast<std::size_t>(j)])
        within = false;
    }
    if (within) {
      c.pass("actual inputs", "finite and within the declared limits");
    } else {
      c.fail("actual inputs",
             "non-finite or outside the declared input limits at the "
             "operating point");
    }
  } catch (const std::exception& e) {
    c.fail("actual inputs", e.what());
  }
  return report;
}

PlantCheckReport check_plugin(const std::filesystem::path& library, const ParameterSet& params) {
  PlantCheckReport report;
  report.path = library;
  LoadedPlant loaded;
  try {
    loaded = load_plant_library(library, params);
  } catch (const PluginError& e) {
    report.items.push_back(
        {Level::kFailure, "load", std::string(kind_name(e.kind())) + ": " + e.what()});
    return report;
  } catch (const InvalidArgument& e) {
    // The library is sound but needs parameters to be configured (e.g. `linear`).
    report.items.push_back({Level::kWarning, "load",
                            std::string("loaded, but not configurable with the parameters "
                                        "given, so not checked further: ") +
                                e.what()});
    return report;
  } catch (const std::exception& e) {
    report.items.push_back({Level::kFailure, "load", e.what()});
    return report;
  }
  report.items.push_back({Level::kPass, "load",
                          "ABI record matches, factory made '" + loaded.info.name +
                              "', configured with " +
                              (params.values().empty() ? "its defaults" : "the given parameters")});
  PlantCheckReport plant = check_plant(*loaded.plant);
  report.plant = plant.plant;
  report.items.insert(report.items.end(), plant.items.begin(), plant.items.end());
  return report;
}

namespace {

// One line per field; backslash, newline and tab escaped.
std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\\')
      out += "\\\\";
    else if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else
      out += c;
  }
  return out;
}

std::string unescaped(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\\' || i + 1 == text.size()) {
      out += text[i];
      continue;
    }
    const char c = text[++i];
    out += c == 'n' ? '\n' : (c == 't' ? '\t' : c);
  }
  return out;
}

}  // namespace

PlantCheckReport check_plugin_isolated(const std::filesystem::path& library,
                                       const ParameterSet& params) {
  const IsolatedResult r = run_isolated([&] {
    const PlantCheckReport report = check_plugin(library, params);
    std::string text = escaped(report.plant) + "\n";
    for (const auto& item : report.items) {
      text += std::to_string(static_cast<int>(item.level)) + "\t" + escaped(item.check) + "\t" +
              escaped(item.detail) + "\n";
    }
    return text;
  });
  PlantCheckReport report;
  report.path = library;
  if (!r.completed || r.threw) {
    report.items.push_back(
        {Level::kFailure, "load",
         "the library " + (r.completed ? "threw: " + r.output : r.failure) +
             " while it was loaded and checked in a child process; fix its static "
             "initializers, factory and derivatives (smc itself was not affected)"});
    return report;
  }
  std::istringstream lines(r.output);
  std::string line;
  std::getline(lines, line);
  report.plant = unescaped(line);
  while (std::getline(lines, line)) {
    const std::size_t a = line.find('\t');
    const std::size_t b = line.find('\t', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    report.items.push_back({static_cast<Level>(std::stoi(line.substr(0, a))),
                            unescaped(line.substr(a + 1, b - a - 1)),
                            unescaped(line.substr(b + 1))});
  }
  return report;
}

std::string format_report(const PlantCheckReport& report) {
  std::ostringstream out;
  out << (report.path.empty() ? report.plant : report.path.string()) << "\n";
  for (const auto& item : report.items) {
    const char* tag =
        item.level == Level::kPass ? "PASS" : (item.level == Level::kWarning ? "WARN" : "FAIL");
    out << "  " << tag << "  " << item.check << ": " << item.detail << "\n";
  }
  out << (report.passed() ? "  passed\n" : "  FAILED\n");
  return out.str();
}

}  // namespace smc
