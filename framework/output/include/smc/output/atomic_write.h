#pragma once
/// @file atomic_write.h
/// Writing files so that readers see either the old content or the whole new one.

#include <filesystem>
#include <string_view>

namespace smc::output {

/// Writes `content` to a temporary file beside `target`, flushes it, and renames it over
/// `target`. On failure the temporary is removed and `target` is untouched.
/// @throws Error naming the path and the system's reason.
void atomic_write(const std::filesystem::path& target, std::string_view content);

}  // namespace smc::output
