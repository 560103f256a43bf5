// Piecewise linear through (times[i], values[i]), held before the first and after the last.
#include <smc/base/format.h>
#include <smc/core/component.h>
#include <smc/core/reference.h>
#include <algorithm>

#include "references/reference_detail.h"

namespace smc {

namespace {

constexpr const char* kName = "table";

class Table final : public Reference {
 public:
  Table(std::vector<double> times, std::vector<double> values)
      : times_(std::move(times)), values_(std::move(values)) {}
  std::string name() const override { return kName; }
  double value(double t) const override {
    if (t <= times_.front()) return values_.front();
    if (t >= times_.back()) return values_.back();
    const auto it = std::upper_bound(times_.begin(), times_.end(), t);
    const std::size_t i = static_cast<std::size_t>(it - times_.begin());
    const double w = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
    return values_[i - 1] + w * (values_[i] - values_[i - 1]);
  }

 private:
  std::vector<double> times_;
  std::vector<double> values_;
};

std::vector<double> to_list(const ParameterSet& p, const char* name) {
  const ParameterValue& value = p.at(name);
  if (const double* d = std::get_if<double>(&value)) return {*d};
  const Eigen::VectorXd& v = p.vector(name);
  return {v.data(), v.data() + v.size()};
}

}  // namespace

std::unique_ptr<Reference> make_table_reference(std::vector<double> times,
                                                std::vector<double> values) {
  if (times.empty()) throw ParameterError(kName, "times", "give at least one (time, value) point");
  if (times.size() != values.size()) {
    throw ParameterError(kName, "values",
                         std::to_string(times.size()) + " times but " +
                             std::to_string(values.size()) + " values; give one value per time");
  }
  for (std::size_t i = 0; i < times.size(); ++i) {
    detail::check_finite(times[i], kName, "times");
    detail::check_finite(values[i], kName, "values");
    if (i > 0 && !(times[i] > times[i - 1])) {
      throw ParameterError(kName, "times",
                           "must increase strictly; time " + std::to_string(i + 1) + " (" +
                               format_number(times[i]) + ") is not after time " +
                               std::to_string(i) + " (" + format_number(times[i - 1]) + ")");
    }
  }
  return std::make_unique<Table>(std::move(times), std::move(values));
}

namespace reference {

const ReferenceComponent& table_component() {
  static const ReferenceComponent c{
      {kName,
       "piecewise linear through (times, values), held outside",
       {{"times",
         ParameterKind::kVector,
         "strictly increasing instants",
         "s",
         std::nullopt,
         {ParameterKind::kScalar}},
        {"values",
         ParameterKind::kVector,
         "the command at each instant",
         "output unit",
         std::nullopt,
         {ParameterKind::kScalar}}},
       parameter_set({{"times", Eigen::VectorXd(Eigen::Vector2d(0.0, 1.0))},
                      {"values", Eigen::VectorXd(Eigen::Vector2d(0.0, 1.0))}})},
      [](const ParameterSet& p) {
        return make_table_reference(to_list(p, "times"), to_list(p, "values"));
      }};
  return c;
}

}  // namespace reference

}  // namespace smc
