// The registry of in-process plants, and their loading.

#include <smc/process_plants.h>

#include "loader_detail.h"

#include <cctype>
#include <map>
#include <mutex>

#include <smc/base/error.h>
#include <smc/base/nearest.h>

namespace smc {

namespace {

using Kind = PluginError::Kind;

std::mutex& registry_mutex() {
  static std::mutex mutex;
  return mutex;
}

std::map<std::string, PlantFactory>& registry() {
  static std::map<std::string, PlantFactory> factories;
  return factories;
}

PlantFactory find_factory(const std::string& reference) {
  const std::lock_guard<std::mutex> lock(registry_mutex());
  const auto it = registry().find(reference);
  return it == registry().end() ? PlantFactory{} : it->second;
}

// A fresh plant of `factory`, configured with `params` and checked.
std::shared_ptr<Plant> make_checked(const PlantFactory& factory, const std::string& reference,
                                    const ParameterSet& params) {
  const std::filesystem::path label(reference);
  std::shared_ptr<Plant> plant = detail::guarded(
      Kind::kFactoryThrew,
      "the factory of plant '" + reference + "' threw: ", [&] { return factory(); });
  if (!plant) {
    throw PluginError(Kind::kFactoryThrew,
                      "the factory of plant '" + reference + "' returned no plant");
  }
  const auto info = [&](const char* when) {
    return detail::guarded(Kind::kBadMetadata,
                           "plant '" + reference + "' has inconsistent metadata " + when + ": ",
                           [&] { return plant->info(); });
  };
  const std::string name = info("before configuration").name;
  detail::configure_plant(*plant, params, name, label);
  (void)info("after configuration");
  detail::check_model(*plant, name, label);
  return plant;
}

}  // namespace

bool is_process_reference(const std::string& reference) {
  const std::size_t colon = reference.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == reference.size()) return false;
  if (reference.find('/') != std::string::npos) return false;
  for (std::size_t i = 0; i < colon; ++i) {
    if (std::isalpha(static_cast<unsigned char>(reference[i])) == 0) return false;
  }
  return true;
}

void register_process_plant(const std::string& reference, PlantFactory factory) {
  if (!is_process_reference(reference)) {
    throw InvalidArgument(
        "an in-process plant's reference must be '<scheme>:<name>' (e.g. "
        "'python:msd'), not '" +
        reference + "'");
  }
  if (!factory) throw InvalidArgument("no factory given for plant '" + reference + "'");
  const std::lock_guard<std::mutex> lock(registry_mutex());
  registry()[reference] = std::move(factory);
}

void unregister_process_plant(const std::string& reference) {
  const std::lock_guard<std::mutex> lock(registry_mutex());
  registry().erase(reference);
}

std::vector<std::string> process_plants() {
  const std::lock_guard<std::mutex> lock(registry_mutex());
  std::vector<std::string> names;
  for (const auto& [name, factory] : registry()) names.push_back(name);
  return names;
}

LoadedPlant load_process_plant(const std::string& reference, const ParameterSet& params) {
  PlantFactory factory = find_factory(reference);
  if (!factory) {
    const std::vector<std::string> known = process_plants();
    throw PluginError(Kind::kNotFound,
                      "no plant '" + reference + "' is registered in this process (registered: " +
                          (known.empty() ? std::string("none") : join(known)) +
                          "); register it first (in Python: smc.register_plant(MyPlant))");
  }
  LoadedPlant loaded;
  loaded.path = reference;
  loaded.plant = make_checked(factory, reference, params);
  loaded.info = loaded.plant->info();
  loaded.make_configured = [factory, reference](const ParameterSet& given) {
    return make_checked(factory, reference, given);
  };
  loaded.make_instance = [factory, reference, params] {
    return make_checked(factory, reference, params);
  };
  return loaded;
}

}  // namespace smc
