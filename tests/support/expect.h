#pragma once
// Small helpers for checking errors.

#include <exception>
#include <string>

namespace smc::test {

// what() of the exception `f` throws, or "(no exception)".
template <typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace smc::test
