#include <smc/base/error.h>
#include <smc/base/format.h>
#include <smc/core/plant.h>
#include <cmath>
#include <limits>
#include <set>

namespace smc {

Plant::~Plant() = default;

namespace {

// Names and units are one line of text: they head CSV columns and label figures.
void check_one_line(const std::string& text, const std::string& what) {
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) {
      throw InvalidArgument(what + " '" + text.substr(0, 40) +
                            "...' contains a control character (a newline, tab, ...); names "
                            "and units must be one line of printable text");
    }
  }
}

void check_names(const std::vector<std::string>& names, const std::string& what) {
  std::set<std::string> seen;
  for (const auto& name : names) {
    if (name.empty())
      throw InvalidArgument(what + " name is empty; give every " + what + " a name");
    check_one_line(name, what + " name");
    if (!seen.insert(name).second) {
      throw InvalidArgument(what + " name '" + name + "' appears twice; names must be unique");
    }
  }
}

void check_units(const std::vector<std::string>& units, std::size_t count,
                 const std::string& what) {
  if (!units.empty() && units.size() != count) {
    throw InvalidArgument("there are " + std::to_string(count) + " " + what + "s but " +
                          std::to_string(units.size()) + " " + what + " units; give one unit per " +
                          what + " or none");
  }
  for (const auto& unit : units) check_one_line(unit, what + " unit");
}

}  // namespace

void validate(const PlantInfo& info) {
  if (info.name.empty()) throw InvalidArgument("the plant has an empty name");
  if (info.version.empty()) throw InvalidArgument("plant '" + info.name + "' has no version");
  check_names(info.state_names, "state");
  check_names(info.input_names, "input");
  check_units(info.state_units, info.state_names.size(), "state");
  check_units(info.input_units, info.input_names.size(), "input");
  const auto check_limits = [&](const std::vector<double>& limits, const std::string& what) {
    if (!limits.empty() && limits.size() != info.input_names.size()) {
      throw InvalidArgument(
          "plant '" + info.name + "' gives " +
          plural(static_cast<long long>(limits.size()), "input " + what + " limit") + " for " +
          plural(static_cast<long long>(info.input_names.size()), "input") +
          "; give one per input or none");
    }
    for (double v : limits) {
      if (std::isnan(v)) throw InvalidArgument("plant '" + info.name + "' has a NaN input limit");
    }
  };
  check_limits(info.input_min, "lower");
  check_limits(info.input_max, "upper");
  for (std::size_t i = 0; i < info.input_min.size() && i < info.input_max.size(); ++i) {
    if (!(info.input_min[i] <= info.input_max[i])) {
      throw InvalidArgument("plant '" + info.name + "': input '" + info.input_names[i] +
                            "' has its lower limit above its upper limit");
    }
  }
}

PlantInfo Plant::info() const {
  PlantInfo result = do_info();
  validate(result);
  return result;
}

void Plant::configure(const ParameterSet& given) {
  const PlantInfo before = do_info();
  const ParameterSet resolved = resolve_parameters(do_parameters(), given, before.name);
  configured_ = false;
  do_configure(resolved);
  resolved_ = resolved;
  const PlantInfo after = info();
  if (after.state_names.empty() || after.input_names.empty()) {
    throw InvalidArgument("plant '" + after.name +
                          "' reports no states or no inputs after configuration");
  }
  n_ = static_cast<Eigen::Index>(after.state_names.size());
  m_ = static_cast<Eigen::Index>(after.input_names.size());
  const double inf = std::numeric_limits<double>::infinity();
  input_min_ = Eigen::VectorXd::Constant(m_, -inf);
  input_max_ = Eigen::VectorXd::Constant(m_, inf);
  for (Eigen::Index i = 0; i < m_; ++i) {
    if (!after.input_min.empty()) input_min_(i) = after.input_min[static_cast<std::size_t>(i)];
    if (!after.input_max.empty()) input_max_(i) = after.input_max[static_cast<std::size_t>(i)];
  }
  configured_ = true;
}

OperatingPoint Plant::do_operating_point() const {
  return {Eigen::VectorXd::Zero(n_), Eigen::VectorXd::Zero(m_)};
}

OperatingPoint Plant::operating_point() const {
  if (!configured_) throw InvalidArgument("plant is not configured: call configure() first");
  OperatingPoint op = do_operating_point();
  if (op.x.size() != n_ || op.u.size() != m_ || !op.x.allFinite() || !op.u.allFinite()) {
    throw InvalidArgument("plant '" + do_info().name + "' gives an operating point of sizes " +
                          std::to_string(op.x.size()) + " and " + std::to_string(op.u.size()) +
                          " (or non-finite); it must have " + plural(n_, "state") + " and " +
                          plural(m_, "input"));
  }
  return op;
}

void Plant::do_actual_inputs(const Eigen::Ref<const Eigen::VectorXd>& /*x*/,
                             const Eigen::Ref<const Eigen::VectorXd>& u,
                             Eigen::Ref<Eigen::VectorXd> actual) const {
  actual = u.cwiseMax(input_min_).cwiseMin(input_max_);
}

LinearModel Plant::linear_model() const {
  if (!configured_) {
    throw InvalidArgument("plant is not configured: call configure() before linear_model()");
  }
  LinearModel model = do_linear_model();
  const PlantInfo meta = do_info();
  if (model.state_names.empty()) model.state_names = meta.state_names;
  if (model.input_names.empty()) model.input_names = meta.input_names;
  if (model.A.rows() != n_ || model.B.cols() != m_) {
    throw InvalidArgument("plant '" + meta.name + "' declares " + plural(n_, "state") + " and " +
                          plural(m_, "input") + ", but its linear model " + "has A " +
                          std::to_string(model.A.rows()) + "x" + std::to_string(model.A.cols()) +
                          " and B " + std::to_string(model.B.rows()) + "x" +
                          std::to_string(model.B.cols()));
  }
  if (model.state_names != meta.state_names || model.input_names != meta.input_names) {
    throw InvalidArgument("plant '" + meta.name +
                          "' names its linear model's channels differently from its info()");
  }
  validate(model);
  return model;
}

void Plant::refuse_call(const char* what, const char* out, Eigen::Index out_size, Eigen::Index x,
                        Eigen::Index u, Eigen::Index got_out) const {
  if (!configured_) throw InvalidArgument("plant is not configured: call configure() first");
  throw InvalidArgument(std::string(what) + "() wants x of size " + std::to_string(n_) +
                        ", u of size " + std::to_string(m_) + " and " + out + " of size " +
                        std::to_string(out_size) + "; got " + std::to_string(x) + ", " +
                        std::to_string(u) + " and " + std::to_string(got_out));
}

}  // namespace smc
