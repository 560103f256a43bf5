#pragma once
// The keyword-argument overrides of the Python functions, applied to a configuration: a value
// sets its dotted key as `--set` does, a dict merges into the table, None removes a key.

#include <pybind11/pybind11.h>

#include <smc/compose/config.h>

namespace smc::python {

/// Applies `overrides` (a dict of dotted key → value, as smc._config.resolve() makes it) to
/// `config`. Call with the GIL held.
///  - A dict value merges into the table at its key: each of its entries is applied as the key
///    "key.entry" would be (a dict entry merges in turn, None removes); the keys and sub-tables
///    it does not name are kept. An empty dict makes the table if it is absent.
///  - None removes the key, as `--unset` does; every removal comes before any setting.
///  - A value with the attribute `_smc_replace` (smc.replace(), its dict in `.table`) replaces
///    the table at its key whole.
///  - Any other value sets the key, as `--set` does, unless the key holds a table, which it
///    would drop with everything in it: that is refused.
/// @throws ConfigError (UnknownKeyError for a removed key that is not there) naming the keyword
///         argument: a value that would drop a table, a key given twice (or inside a key also
///         given), a value TOML cannot hold, a path through a non-table.
void apply_overrides(compose::Config& config, pybind11::handle overrides);

}  // namespace smc::python
