// Configuring and checking a plant once it is made: shared by the library loader and the
// in-process plants.

#include "loader_detail.h"

#include <cmath>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

namespace smc::detail {

namespace {

namespace fs = std::filesystem;
using Kind = PluginError::Kind;

std::string quoted(const fs::path& path) {
  return quoted_path(path);
}

// Reads the plant's nominal model before Plant::linear_model() checks it, so that a
// non-finite model is reported as kNonFinite rather than by whichever check fires first.
// (&RawModel::do_linear_model names the protected member through a derived class, which is
// allowed, and yields a pointer to Plant's member usable on any Plant.)
struct RawModel : Plant {
  static LinearModel of(const Plant& plant) { return (plant.*&RawModel::do_linear_model)(); }
};

// The plugin's own parameter specifications must be consistent before a user's values are
// resolved against them.
std::string first_non_finite(const Eigen::MatrixXd& matrix, const char* name) {
  for (Eigen::Index j = 0; j < matrix.cols(); ++j) {
    for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
      if (!std::isfinite(matrix(i, j))) {
        std::ostringstream out;
        out << name << "(" << i << ", " << j << ") = " << matrix(i, j);
        return out.str();
      }
    }
  }
  return {};
}

}  // namespace

void check_specs(const std::vector<ParameterSpec>& specs, const std::string& plant,
                 const fs::path& path) {
  std::set<std::string> seen;
  for (const auto& spec : specs) {
    const std::string where = "plant '" + plant + "' in " + quoted(path.filename()) + " declares ";
    if (spec.name.empty()) {
      throw PluginError(Kind::kBadMetadata, where + "a parameter with no name");
    }
    if (!seen.insert(spec.name).second) {
      throw PluginError(Kind::kBadMetadata, where + "parameter '" + spec.name + "' twice");
    }
    if (spec.default_value && kind_of(*spec.default_value) != spec.kind) {
      throw PluginError(Kind::kBadMetadata, where + "parameter '" + spec.name + "' as a " +
                                                to_string(spec.kind) + " but its default is a " +
                                                to_string(kind_of(*spec.default_value)) +
                                                "; fix its do_parameters()");
    }
  }
}

void configure_plant(Plant& plant, const ParameterSet& params, const std::string& name,
                     const fs::path& path) {
  const std::string file = quoted(path.filename());
  const std::vector<ParameterSpec> specs = guarded(
      Kind::kFactoryThrew, "parameters() of plant '" + name + "' in " + file + " threw: ", [&] {
        return plant.parameters();
      });
  check_specs(specs, name, path);
  // A user's unknown, mistyped, non-finite or missing parameter is the user's mistake, not the
  // plugin's: it propagates as InvalidArgument naming the parameter (thrown by the host-side
  // plant runtime, so the exception is host-owned).
  const ParameterSet resolved = resolve_parameters(specs, params, name);

  std::optional<std::string> error;
  try {
    plant.configure(params);
  } catch (const std::exception& e) {
    error = e.what();
  } catch (...) {
    error = "an exception not derived from std::exception";
  }
  if (!error) return;
  // Plant::configure() stores the resolved values only after do_configure() returned, so a
  // stored set means the plant accepted the values and the later metadata checks failed.
  bool accepted = !plant.parameter_values().values().empty();
  if (resolved.values().empty()) {
    // Nothing to tell the cases apart by: decide by the metadata itself.
    try {
      const PlantInfo info = plant.info();
      accepted = info.state_names.empty() || info.input_names.empty();
    } catch (const std::exception&) {
      accepted = true;
    }
  }
  if (accepted) {
    throw PluginError(Kind::kBadMetadata,
                      "plant '" + name + "' in " + file +
                          " has inconsistent metadata after configuration: " + *error);
  }
  throw PluginError(Kind::kFactoryThrew, "plant '" + name + "' (" + path.string() +
                                             ") refused its parameters: " + *error);
}

void check_model(const Plant& plant, const std::string& name, const fs::path& path) {
  const std::string file = quoted(path.filename());
  const LinearModel raw = guarded(
      Kind::kFactoryThrew, "linear_model() of plant '" + name + "' in " + file + " threw: ", [&] {
        return RawModel::of(plant);
      });
  for (const auto& [matrix, label] : {std::pair{&raw.A, "A"}, std::pair{&raw.B, "B"}}) {
    const std::string bad = first_non_finite(*matrix, label);
    if (!bad.empty()) {
      throw PluginError(Kind::kNonFinite, "plant '" + name + "' in " + file +
                                              " has a non-finite nominal model: " + bad +
                                              "; check its parameters and its do_linear_model()");
    }
  }
  guarded(Kind::kBadMetadata, "plant '" + name + "' in " + file + " has an inconsistent model: ",
          [&] { return plant.linear_model(); });
}

}  // namespace smc::detail
