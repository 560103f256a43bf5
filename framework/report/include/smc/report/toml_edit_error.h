#pragma once
/// @file toml_edit_error.h
/// The error of an in-place TOML edit (toml_edit.h).

#include <smc/base/error.h>

namespace smc::report {

/// An edit the text does not allow in place (the caller writes the whole table instead).
class TomlEditError : public Error {
 public:
  using Error::Error;
};

}  // namespace smc::report
