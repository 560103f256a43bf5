#pragma once
/// @file plugin_test_util.h
/// Shared helpers of the plugin tests: fixture locations, scoped environment and working
/// directory, and a check that a PluginError has the expected kind and message parts.

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include <smc/base/error.h>
#include <smc/core/parameters.h>
#include <smc/plugin_loader.h>

namespace smc::test {

/// Every parameter a scalar with a unit, a description and a default.
inline void expect_documented_scalars(const std::vector<ParameterSpec>& specs) {
  for (const auto& spec : specs) {
    EXPECT_EQ(spec.kind, ParameterKind::kScalar) << spec.name;
    EXPECT_FALSE(spec.unit.empty()) << spec.name;
    EXPECT_FALSE(spec.description.empty()) << spec.name;
    EXPECT_TRUE(spec.default_value.has_value()) << spec.name;
  }
}

inline std::filesystem::path fixture_dir() {
  return SMC_FIXTURE_PLUGIN_DIR;
}
inline std::filesystem::path shadow_dir() {
  return SMC_SHADOW_PLUGIN_DIR;
}
inline std::filesystem::path real_plugin_dir() {
  return SMC_REAL_PLUGIN_DIR;
}
inline std::filesystem::path fixture(const std::string& name) {
  return fixture_dir() / (name + ".so");
}
inline std::filesystem::path real_plugin(const std::string& name) {
  return real_plugin_dir() / (name + ".so");
}

/// Sets (or, with nullopt, unsets) an environment variable for the scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, std::optional<std::string> value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) {
      setenv(name, value->c_str(), 1);
    } else {
      unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      setenv(name_, old_->c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

/// Changes the working directory for the scope.
class ScopedCwd {
 public:
  explicit ScopedCwd(const std::filesystem::path& dir) : old_(std::filesystem::current_path()) {
    std::filesystem::current_path(dir);
  }
  ~ScopedCwd() { std::filesystem::current_path(old_); }
  ScopedCwd(const ScopedCwd&) = delete;
  ScopedCwd& operator=(const ScopedCwd&) = delete;

 private:
  std::filesystem::path old_;
};

/// True while the library at `path` is mapped into the process (dlopen with RTLD_NOLOAD).
inline bool library_loaded(const std::filesystem::path& path) {
  void* handle = dlopen(std::filesystem::canonical(path).c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (handle == nullptr) return false;
  dlclose(handle);  // RTLD_NOLOAD still takes a reference.
  return true;
}

/// Runs `call`, expects a PluginError of `kind` whose message has every one of `parts`.
/// Returns the message (empty when nothing or something else was thrown).
inline std::string expect_plugin_error(const std::function<void()>& call, PluginError::Kind kind,
                                       std::initializer_list<std::string> parts) {
  try {
    call();
  } catch (const PluginError& e) {
    const std::string message = e.what();
    EXPECT_EQ(static_cast<int>(e.kind()), static_cast<int>(kind)) << message;
    for (const auto& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos)
          << "expected '" << part << "' in: " << message;
    }
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected a PluginError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected a PluginError, nothing was thrown";
  return {};
}

/// Runs `call`, expects an InvalidArgument whose message has every one of `parts`.
inline std::string expect_invalid_argument(const std::function<void()>& call,
                                           std::initializer_list<std::string> parts) {
  try {
    call();
  } catch (const PluginError& e) {
    ADD_FAILURE() << "expected an InvalidArgument, got a PluginError: " << e.what();
    return {};
  } catch (const InvalidArgument& e) {
    const std::string message = e.what();
    for (const auto& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos)
          << "expected '" << part << "' in: " << message;
    }
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected an InvalidArgument, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected an InvalidArgument, nothing was thrown";
  return {};
}

}  // namespace smc::test
