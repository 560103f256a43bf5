#pragma once
/// @file nearest.h
/// Suggestions for misspelt names.

#include <smc/base/export.h>
#include <string>
#include <vector>

namespace smc {

/// Levenshtein distance between two strings.
SMC_API std::size_t edit_distance(const std::string& a, const std::string& b);

/// The candidate closest to `name`, or "" when none is within max(2, ⌈len/2⌉) edits of it.
SMC_API std::string nearest(const std::string& name, const std::vector<std::string>& candidates);

/// " (did you mean 'x'?)" or "" when nothing is close.
SMC_API std::string did_you_mean(const std::string& name,
                                 const std::vector<std::string>& candidates);

/// "a, b, c".
SMC_API std::string join(const std::vector<std::string>& items,
                         const std::string& separator = ", ");

}  // namespace smc
