#pragma once
/// @file nearest.h
/// Suggestions for misspelt names.

#include <smc/base/export.h>
#include <optional>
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

/// Position of `name` in `names`, or nullopt. The one name lookup of smc (states, inputs,
/// outputs).
SMC_API std::optional<std::size_t> position_of(const std::vector<std::string>& names,
                                               const std::string& name);

/// "no state named 'hh' (did you mean 'h'?); the states are: u, w, q, h" for kind "state".
SMC_API std::string no_such_name(const std::string& kind, const std::string& name,
                                 const std::vector<std::string>& names);

/// position_of(), or the no_such_name() message.
/// @throws InvalidArgument when `name` is not in `names`.
SMC_API std::size_t index_of(const std::string& kind, const std::string& name,
                             const std::vector<std::string>& names);

}  // namespace smc
