#pragma once
// Runs the smc executable as a user would and captures its exit code and output.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace smc::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// `p` as one shell word: single-quoted, a quote inside written as '\''.
inline std::string sh(const std::filesystem::path& p) {
  std::string out = "'";
  for (char c : p.string()) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// A fresh empty folder under the system temp folder, removed on destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("smc_test_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto file = path_ / name;
    std::ofstream(file) << text;
    return file;
  }

 private:
  std::filesystem::path path_;
};

inline std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `command` through the shell: its stdout, its stderr and its exit code.
inline CommandResult run_shell(const std::string& command) {
  TempDir tmp;
  const auto err_file = tmp.path() / "stderr";
  CommandResult result;
  FILE* pipe = ::popen((command + " 2>'" + err_file.string() + "'").c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) result.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = read_file(err_file);
  return result;
}

#ifdef SMC_EXE
// Runs `SMC_EXE args` through the shell with SMC_PLUGIN_PATH cleared; `args` is shell text.
inline CommandResult run_smc(const std::string& args, const std::string& env = "") {
  return run_shell("env -u SMC_PLUGIN_PATH " + env + " '" + std::string(SMC_EXE) + "' " + args);
}
#endif  // SMC_EXE

}  // namespace smc::test
