#pragma once
/// @file component.h
/// Components described by their parameters: a designer, reaching law, smoothing scheme,
/// reference signal or integrator declares its name, a one-line summary and its parameters
/// (the ParameterSpec of plants), an example of them, and a factory from a ParameterSet.
/// Configuration files, the study API, listings and the tests that cover every member all go
/// through these descriptions.

#include <smc/base/error.h>
#include <smc/core/parameters.h>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace smc {

/// The identity card of one component.
struct ComponentInfo {
  std::string name;                       ///< Registry name, e.g. "super_twisting".
  std::string summary;                    ///< One line for listings and help.
  std::vector<ParameterSpec> parameters;  ///< What the factory reads.
  /// Parameters that build the component on the example plant, the double integrator
  /// ẋ1 = x2, ẋ2 = u (2 states, 1 input: a law's example builds it for m = 1 sliding variable,
  /// a designer's for this model, an integrator's for dt = 1e-3). The tests that cover every
  /// member of a family give each its example, so every member declares one (an empty set
  /// when its defaults suffice); the families test fails for a member without one, or whose
  /// example does not build.
  std::optional<ParameterSet> example;
};

/// A ParameterSet from name-value pairs, e.g. parameter_set({{"k", 2.0}}).
ParameterSet parameter_set(std::initializer_list<std::pair<std::string, ParameterValue>> values);

/// Merges `given` over the defaults of `info.parameters` (see resolve_parameters).
/// @throws ParameterError for an unknown name (with the nearest one), a wrong kind, a
///         non-finite number or a missing required parameter.
ParameterSet resolve_component_parameters(const ComponentInfo& info, const ParameterSet& given);

/// One entry of a family: its description and a factory. The factory receives the parameters
/// already resolved against `info.parameters` (defaults filled in, kinds checked) plus the
/// family's context (the plant's linear model, the number of sliding variables, ...).
template <typename Product, typename... Context>
struct Component {
  ComponentInfo info;
  std::function<Product(const ParameterSet&, Context...)> make;

  /// Resolves `given` against the specs and calls the factory.
  /// @throws ParameterError naming the component and the parameter.
  Product build(const ParameterSet& given, Context... context) const {
    return make(resolve_component_parameters(info, given), context...);
  }
};

/// The entry named `name` in `family`, whose members are called `what` in messages
/// ("reaching law", "designer").
/// @throws InvalidArgument for an unknown name, with the nearest one and the list.
template <typename Entry>
const Entry& find_component(const std::vector<Entry>& family, const std::string& name,
                            const std::string& what);

/// Names of a family, in its order.
template <typename Entry>
std::vector<std::string> component_names(const std::vector<Entry>& family) {
  std::vector<std::string> names;
  for (const Entry& e : family) names.push_back(e.info.name);
  return names;
}

/// The message of find_component for an unknown name.
std::string unknown_component_message(const std::string& what, const std::string& name,
                                      const std::vector<std::string>& names);

template <typename Entry>
const Entry& find_component(const std::vector<Entry>& family, const std::string& name,
                            const std::string& what) {
  for (const Entry& e : family) {
    if (e.info.name == name) return e;
  }
  throw InvalidArgument(unknown_component_message(what, name, component_names(family)));
}

// Reading values the way components accept them.

/// A per-channel value: a scalar (the same for all m channels) or a vector of m entries.
/// @throws ParameterError otherwise.
Eigen::VectorXd per_channel(const ParameterSet& p, const std::string& component,
                            const std::string& name, Eigen::Index m);

/// Every entry of `v` finite and > 0 (or ≥ 0 with `zero_ok`).
/// @throws ParameterError naming the channel.
void check_positive(const Eigen::VectorXd& v, const std::string& component, const std::string& name,
                    bool zero_ok = false);

}  // namespace smc
