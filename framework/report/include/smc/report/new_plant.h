#pragma once
/// @file new_plant.h
/// `smc new-plant NAME [DIR]`: a fresh copy of plugins/template, renamed.

#include <filesystem>
#include <string>
#include <vector>

namespace smc::report {

/// Writes the template into `dir` (default ./NAME) with mass_spring_damper renamed to `name`
/// (file names, the plant name, the class name MassSpringDamper → CamelCase, the CMake option).
/// The folder is staged and renamed into place.
/// @throws Error if `name` is not a lower-case identifier ([a-z][a-z0-9_]*), or `dir` exists
///         and is not empty (unless `force`, which replaces it).
/// @returns the files written, relative to `dir`.
std::vector<std::string> new_plant(const std::string& name, const std::filesystem::path& dir,
                                   bool force = false);

}  // namespace smc::report
