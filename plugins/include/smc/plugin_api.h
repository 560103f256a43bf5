#pragma once
/// @file plugin_api.h
/// Everything a plant plugin needs: the Plant base class, the smc exceptions, the registration
/// macro and the optional fused RK4 step (SMC_PLANT_RK4_STEP, rk4_step.h).
///
/// A plugin is one C++ file:
/// @code
///   #include <smc/plugin_api.h>
///   class MyPlant final : public smc::Plant { ... };
///   SMC_REGISTER_PLANT(MyPlant)
/// @endcode
/// built as a CMake MODULE library named after the plant (the file's stem is the plant name).
/// The macro exports an ABI record `smc_plugin_abi` that the loader checks before it calls
/// anything, and a factory `smc_create_plant`.

#include <smc/base/error.h>  // smc::InvalidArgument, for plants refusing a parameter value.
#include <smc/core/plant.h>
#include <smc/core/rk4_step.h>
#include <Eigen/Core>
#include <boost/config.hpp>
#include <boost/dll/alias.hpp>
#include <cstdint>
#include <memory>
#include <string>

namespace smc::plugin {

/// Bumped whenever Plant, PlantInfo, ParameterSpec or the factory signature change.
inline constexpr std::uint32_t kAbiVersion = 5;

/// Plain-data record a plugin exports; compared field by field with the host's.
struct AbiRecord {
  std::uint32_t abi_version;
  std::uint32_t record_size;
  std::uint32_t record_align;
  std::uint32_t plant_info_size;
  std::uint32_t string_size;
  std::uint32_t matrix_size;
  int eigen_world;
  int eigen_major;
  int eigen_minor;
  int eigen_max_align_bytes;
};

/// The record of the code being compiled now.
constexpr AbiRecord current_abi_record() {
  return AbiRecord{kAbiVersion,
                   static_cast<std::uint32_t>(sizeof(AbiRecord)),
                   static_cast<std::uint32_t>(alignof(AbiRecord)),
                   static_cast<std::uint32_t>(sizeof(PlantInfo)),
                   static_cast<std::uint32_t>(sizeof(std::string)),
                   static_cast<std::uint32_t>(sizeof(Eigen::MatrixXd)),
                   EIGEN_WORLD_VERSION,
                   EIGEN_MAJOR_VERSION,
                   EIGEN_MINOR_VERSION,
                   EIGEN_MAX_ALIGN_BYTES};
}

/// Signature of the exported factory.
using Factory = std::unique_ptr<Plant>();

}  // namespace smc::plugin

/// Exports `record` as the ABI record and a factory making `PlantClass`. Plugins use
/// SMC_REGISTER_PLANT; this form exists for tests that need a foreign record.
#define SMC_REGISTER_PLANT_WITH_RECORD(PlantClass, record)                               \
  extern "C" BOOST_SYMBOL_EXPORT const ::smc::plugin::AbiRecord smc_plugin_abi;          \
  extern "C" BOOST_SYMBOL_EXPORT const ::smc::plugin::AbiRecord smc_plugin_abi = record; \
  namespace smc_plugin_detail {                                                          \
  std::unique_ptr<::smc::Plant> create_plant() {                                         \
    return std::make_unique<PlantClass>();                                               \
  }                                                                                      \
  }                                                                                      \
  BOOST_DLL_ALIAS(smc_plugin_detail::create_plant, smc_create_plant)

/// Registers `PlantClass` (default-constructible, derived from smc::Plant) as this plugin's
/// plant. Use once per plugin, at namespace scope.
#define SMC_REGISTER_PLANT(PlantClass) \
  SMC_REGISTER_PLANT_WITH_RECORD(PlantClass, ::smc::plugin::current_abi_record())
