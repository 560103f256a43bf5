// The generated folder compiled with the host's C compiler and loaded.

#include <smc/base/error.h>
#include <smc/codegen/sil.h>

#include <dlfcn.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>
#include <vector>

#include "sil_code.h"

extern char** environ;

namespace smc::codegen {

namespace {

[[noreturn]] void bad_folder(const std::filesystem::path& dir, const std::string& why) {
  throw CodegenError(CodegenError::Kind::kBadDirectory,
                     "generated controller folder '" + dir.string() + "': " + why +
                         "; write it with smc codegen CONFIG --out " + dir.string());
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The compiler: $CC when set, else cc, found on PATH.
std::string compiler() {
  const char* cc = std::getenv("CC");
  const std::string name = cc != nullptr && *cc != '\0' ? cc : "cc";
  if (name.find('/') != std::string::npos) {
    if (::access(name.c_str(), X_OK) == 0) return name;
  } else if (const char* path = std::getenv("PATH")) {
    std::stringstream folders(path);
    std::string folder;
    while (std::getline(folders, folder, ':')) {
      const std::filesystem::path candidate = std::filesystem::path(folder) / name;
      if (!folder.empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
  }
  throw CodegenError(CodegenError::Kind::kNoCompiler,
                     "no C compiler '" + name +
                         "' to build the generated controller in the loop: install gcc "
                         "(scripts/setup.sh does) or set CC");
}

// Runs argv with its output into `log`; the exit status, or -1 when it ran past `timeout`.
int run(const std::vector<std::string>& argv, const std::filesystem::path& log,
        std::chrono::seconds timeout) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int failed = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (failed != 0) return 127;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (true) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
    if (done < 0 && errno != EINTR) return 128;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// The adapter: double in and out, the folder's real inside, and the sizes to check.
std::string adapter(const GeneratedFolder& f) {
  const std::string P = f.prefix, R = f.prefix + "_real";
  const std::string n = std::to_string(f.n), m = std::to_string(f.m), p = std::to_string(f.p),
                    ns = std::to_string(f.ns), q = std::to_string(f.q);
  // The step's first argument: the n states, or the q measured outputs.
  const std::string in = f.q > 0 ? q : n;
  return "#include \"" + P +
         ".h\"\n#include <stddef.h>\n"
         "size_t smc_sil_state_size(void) { return sizeof(" +
         P +
         "_state); }\n"
         "void smc_sil_sizes(int* n, int* m, int* p, int* ns, int* q) { *n = " +
         n + "; *m = " + m + "; *p = " + p + "; *ns = " + ns + "; *q = " + q +
         "; }\n"
         "void smc_sil_init(void* st) { " +
         P + "_init((" + P +
         "_state*)st); }\n"
         "int smc_sil_step(void* st, const double* x, const double* r, double* u, double* s) {\n"
         "  " +
         R + " xr[" + in + "], rr[" + std::to_string(std::max<Eigen::Index>(f.p, 1)) + "], ur[" +
         m +
         "];\n  int i, code;\n"
         "  for (i = 0; i < " +
         in + "; ++i) xr[i] = (" + R +
         ")x[i];\n"
         "  for (i = 0; i < " +
         p + "; ++i) rr[i] = (" + R +
         ")r[i];\n"
         "  code = " +
         P + "_step((" + P + "_state*)st, xr, " + (f.p > 0 ? "rr" : "NULL") +
         ", ur);\n"
         "  for (i = 0; i < " +
         m +
         "; ++i) u[i] = (double)ur[i];\n"
         "  for (i = 0; i < " +
         ns + "; ++i) s[i] = (double)((" + P +
         "_state*)st)->s[i];\n"
         "  return code;\n}\n";
}

}  // namespace

GeneratedFolder read_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) bad_folder(dir, "no such folder");
  const std::filesystem::path manifest = dir / "codegen.json";
  if (!std::filesystem::is_regular_file(manifest, ec)) bad_folder(dir, "no codegen.json in it");
  GeneratedFolder f;
  f.dir = dir;
  try {
    const nlohmann::json j = nlohmann::json::parse(read_text(manifest));
    f.prefix = j.at("prefix").get<std::string>();
    const std::string real = j.at("real").get<std::string>();
    if (real != "double" && real != "float")
      bad_folder(dir, "codegen.json has real '" + real + "'");
    f.real = real == "float" ? Real::kFloat : Real::kDouble;
    f.n = j.at("states").get<Eigen::Index>();
    f.m = j.at("inputs").get<Eigen::Index>();
    f.p = j.at("commands").get<Eigen::Index>();
    f.ns = j.at("sliding").get<Eigen::Index>();
    const auto limits = [&](const char* key, double none) {
      const nlohmann::json& list = j.at(key);
      Eigen::VectorXd v(static_cast<Eigen::Index>(list.size()));
      for (std::size_t i = 0; i < list.size(); ++i) {
        v(static_cast<Eigen::Index>(i)) = list[i].is_null() ? none : list[i].get<double>();
      }
      return v;
    };
    f.u_min = limits("u_min", -std::numeric_limits<double>::infinity());
    f.u_max = limits("u_max", std::numeric_limits<double>::infinity());
    f.q = j.value("measured", Eigen::Index{0});
    f.fingerprint = j.at("fingerprint").get<std::string>();
    f.config_hash = j.at("config_hash").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    bad_folder(dir, std::string("codegen.json is malformed (") + e.what() + ")");
  }
  if (const std::string why = prefix_refusal(f.prefix); !why.empty()) bad_folder(dir, why);
  if (f.n <= 0 || f.m <= 0 || f.ns <= 0 || f.p < 0 || f.q < 0) {
    bad_folder(dir, "codegen.json has no sizes");
  }
  if (f.u_min.size() != f.m || f.u_max.size() != f.m) {
    bad_folder(dir, "codegen.json's limits do not have one entry per input");
  }
  for (const std::string& file : {f.prefix + ".c", f.prefix + ".h"}) {
    if (!std::filesystem::is_regular_file(dir / file, ec)) bad_folder(dir, "no " + file + " in it");
  }
  return f;
}

std::shared_ptr<const CompiledCode> compile(const GeneratedFolder& f) {
  const std::string cc = compiler();
  std::random_device seed;
  const std::filesystem::path work =
      std::filesystem::temp_directory_path() /
      ("smc-sil-" + std::to_string(::getpid()) + "-" + std::to_string(seed()));
  std::filesystem::create_directories(work);
  const auto cleanup = [&] {
    std::error_code ec;
    std::filesystem::remove_all(work, ec);
  };
  const std::filesystem::path shim = work / "smc_sil_adapter.c", library = work / "generated.so",
                              log = work / "compile.log";
  {
    std::ofstream out(shim);
    out << adapter(f);
  }
  const std::vector<std::string> argv = {cc,
                                         "-std=c99",
                                         "-O2",
                                         "-ffp-contract=off",
                                         "-fPIC",
                                         "-shared",
                                         "-I" + f.dir.string(),
                                         "-o",
                                         library.string(),
                                         (f.dir / (f.prefix + ".c")).string(),
                                         shim.string(),
                                         "-lm"};
  const int status = run(argv, log, std::chrono::seconds(120));
  if (status != 0) {
    const std::string words = read_text(log);
    cleanup();
    throw CodegenError(CodegenError::Kind::kCompileFailed,
                       "the generated controller in " + f.dir.string() + " did not compile with " +
                           cc + (status < 0 ? " within 120 s" : "") + ":\n" + words +
                           "regenerate it with smc codegen, or set CC to a C99 compiler");
  }
  void* handle = ::dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  cleanup();  // The loaded object stays mapped.
  if (handle == nullptr) {
    throw CodegenError(CodegenError::Kind::kCompileFailed,
                       "the compiled controller of " + f.dir.string() +
                           " did not load: " + std::string(::dlerror()));
  }
  auto code = std::make_shared<CompiledCode>(f, handle);
  return code;
}

}  // namespace smc::codegen
