// Seeded mutation fuzzing of the configuration path: TOML reader, composer (design and
// simulation set-up) and a short flight, starting from every shipped example and the
// regression cases of earlier findings. Bounded in time (SMC_FUZZ_SECONDS, default 20) and
// reproducible: the seed is printed, and SMC_FUZZ_SEED replays it.
//
// Properties, for every mutated configuration:
//   - nothing but smc's own errors is thrown (anything else is an "internal error");
//   - a configuration error names where the value came from (the source, or the --set);
//   - a run that flies ends completed or diverged with every metric finite, and a run that
//     stopped says why.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <smc/compose/config.h>
#include <smc/compose/simulate_config.h>
#include <smc/report/run_report.h>

namespace smc {
namespace {
namespace config_fuzz_test {

namespace fs = std::filesystem;

struct Seed {
  std::string name;
  std::string text;
};

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The shipped examples, then the regression cases (each an example with overrides folded in).
std::vector<Seed> corpus() {
  std::vector<Seed> seeds;
  for (const char* plant : {"aircraft_longitudinal", "inverted_pendulum", "linear"}) {
    const fs::path dir = fs::path(SMC_PROJECT_DIR) / "plants" / plant / "examples";
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) seeds.push_back({f.filename().string(), read(f)});
  }
  const std::string ex2 =
      read(fs::path(SMC_PROJECT_DIR) / "plants/aircraft_longitudinal/examples/example2.toml");
  const std::vector<std::pair<std::string, std::string>> findings = {
      {"title_injection", "title = \"x\\nsystem \\\"touch pwned\\\"\\n#\"\n"},
      {"huge_run", "[simulation]\nt_final = 1e9\ndt = 1e-9\n"},
      {"rho_overflow", "[reaching]\nlaw = \"unit_vector\"\nlambda = [-3.0, -3.0]\nrho = 1e308\n"},
      {"delta_tiny", "[smoothing]\nkind = \"unit_vector_delta\"\ndelta = 1e-308\n"},
      {"st_overflow", "[reaching]\nlaw = \"super_twisting\"\nk1 = 1e308\nk2 = 1e308\n"},
      {"lambda_huge",
       "[reaching]\nlaw = \"unit_vector\"\nlambda = [[-1.0, 1e300], [0.0, -1.0]]\n"
       "rho = 10.0\n"},
      {"q_huge", "[reaching]\nlaw = \"exponential\"\nk = 1.0\nq = 1e308\n"},
      {"w_max_huge", "[uncertainty]\nw_max = 1e308\n"},
      {"Q_tiny", "[surface]\ndesigner = \"lqr\"\nQ = 1e-300\n"},
      {"Q_huge", "[surface]\ndesigner = \"lqr\"\nQ = 1e300\n"},
  };
  for (const auto& [name, section] : findings) {
    // Replace the example's section of the same name (or add it).
    std::string text = ex2;
    const std::string header = section.substr(0, section.find('\n') + 1);
    const std::size_t begin = text.find(header);
    if (header[0] == '[' && begin != std::string::npos) {
      const std::size_t end = text.find("\n[", begin + 1);
      text = text.substr(0, begin) + section +
             (end == std::string::npos ? std::string() : text.substr(end + 1));
    } else if (header[0] == '[') {
      text += "\n" + section;
    } else {
      text = section + text.substr(text.find('\n') + 1);  // Replaces the title line.
    }
    seeds.push_back({"finding_" + name, text});
  }
  return seeds;
}

const std::vector<std::string>& hostile_numbers() {
  static const std::vector<std::string> v = {
      "0",   "-0.0",  "1e308",        "-1e308", "1e-308", "nan",
      "inf", "-inf",  "-1",           "1e15",   "1e16",   "3.5",
      "2",   "1e-12", "1e9",          "-1e-9",  "0.001",  "99999999999999999999",
      "[]",  "[[]]",  "[1.0, [2.0]]", "\"x\"",  "true",   "{}"};
  return v;
}

const std::vector<std::string>& hostile_strings() {
  static const std::vector<std::string> v = {"\"\"",
                                             "\"x\\n#\"",
                                             "\"../../etc/passwd\"",
                                             "\"/dev/zero\"",
                                             "\"@x $y `z`\"",
                                             "\"" + std::string(3000, 'a') + "\"",
                                             "\"identity\"",
                                             "\"rk4\"",
                                             "\"dopri5\"",
                                             "\"super_twisting\"",
                                             "\"tanh\"",
                                             "\"none\"",
                                             "\"error\"",
                                             "\"fixed\"",
                                             "\"table\""};
  return v;
}

class Mutator {
 public:
  explicit Mutator(unsigned seed) : random_(seed) {}

  std::string mutate(std::string text) {
    const int rounds = 1 + pick(4);
    for (int i = 0; i < rounds; ++i) text = once(std::move(text));
    return text;
  }

 private:
  std::size_t pick(std::size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(random_);
  }

  // Positions where a value starts: after "= ".
  std::vector<std::size_t> values(const std::string& text) {
    std::vector<std::size_t> at;
    for (std::size_t p = text.find("= "); p != std::string::npos; p = text.find("= ", p + 1)) {
      at.push_back(p + 2);
    }
    return at;
  }

  std::string once(std::string text) {
    if (text.empty()) return "x";
    switch (pick(7)) {
      case 0: {  // Replace a value by a hostile number or structure.
        const auto at = values(text);
        if (at.empty()) break;
        const std::size_t p = at[pick(at.size())];
        std::size_t end = text.find('\n', p);
        if (end == std::string::npos) end = text.size();
        const bool array = text[p] == '[';
        if (array) end = p + text.substr(p).find(']') + 1;  // A first row or a flat array.
        const auto& n = hostile_numbers();
        return text.substr(0, p) + n[pick(n.size())] + text.substr(std::min(end, text.size()));
      }
      case 1: {  // Replace a value by a hostile string.
        const auto at = values(text);
        if (at.empty()) break;
        const std::size_t p = at[pick(at.size())];
        std::size_t end = text.find('\n', p);
        if (end == std::string::npos) end = text.size();
        const auto& s = hostile_strings();
        return text.substr(0, p) + s[pick(s.size())] + text.substr(end);
      }
      case 2: {  // Delete a line.
        const std::size_t p = text.rfind('\n', pick(text.size()));
        const std::size_t start = p == std::string::npos ? 0 : p + 1;
        const std::size_t end = text.find('\n', start);
        return text.substr(0, start) + (end == std::string::npos ? "" : text.substr(end + 1));
      }
      case 3: {  // Duplicate a line elsewhere.
        const std::size_t start = text.rfind('\n', pick(text.size()));
        const std::size_t s0 = start == std::string::npos ? 0 : start + 1;
        const std::size_t end = text.find('\n', s0);
        const std::string line = text.substr(s0, end == std::string::npos ? end : end - s0 + 1);
        const std::size_t to = text.find('\n', pick(text.size()));
        return to == std::string::npos ? text + "\n" + line
                                       : text.substr(0, to + 1) + line + text.substr(to + 1);
      }
      case 4: {  // Flip, insert or drop a byte.
        const std::size_t p = pick(text.size());
        const int kind = static_cast<int>(pick(3));
        if (kind == 0) text[p] = static_cast<char>(pick(256));
        if (kind == 1) text.insert(p, 1, "[]{}=\"'\\,.#\n0-e"[pick(16)]);
        if (kind == 2) text.erase(p, 1);
        return text;
      }
      case 5:  // Truncate.
        return text.substr(0, pick(text.size()));
      default: {  // Add a key to a random section.
        static const char* keys[] = {"rho",
                                     "delta",
                                     "k",
                                     "q",
                                     "k1",
                                     "k2",
                                     "alpha",
                                     "lambda",
                                     "t_final",
                                     "dt",
                                     "output_every",
                                     "control_period",
                                     "integrator",
                                     "value",
                                     "start",
                                     "initial_state",
                                     "nonlinear_on",
                                     "kind",
                                     "Q",
                                     "diag",
                                     "poles",
                                     "w_max"};
        const std::size_t to = text.find('\n', pick(text.size()));
        const auto& n = hostile_numbers();
        const std::string line =
            std::string(keys[pick(std::size(keys))]) + " = " + n[pick(n.size())] + "\n";
        return to == std::string::npos ? text + "\n" + line
                                       : text.substr(0, to + 1) + line + text.substr(to + 1);
      }
    }
    return text;
  }

  std::mt19937 random_;
};

bool all_finite(const nlohmann::json& j, std::string& where, const std::string& path = "") {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      if (path.empty() && key == "reaching_time") continue;  // null = never reached.
      // null = undefined: no held command to overshoot, never settled, or did not complete.
      if (path.rfind(".tracking.", 0) == 0 && (key == "overshoot" || key == "settling_time")) {
        if (value.is_null()) continue;
      }
      if (!all_finite(value, where, path + "." + key)) return false;
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (!all_finite(j[i], where, path + "[" + std::to_string(i) + "]")) return false;
    }
  } else if (j.is_null() || (j.is_number_float() && !std::isfinite(j.get<double>()))) {
    where = path;
    return false;
  }
  return true;
}

unsigned env_unsigned(const char* name, unsigned fallback) {
  const char* v = std::getenv(name);
  return v == nullptr ? fallback : static_cast<unsigned>(std::strtoul(v, nullptr, 10));
}

TEST(ConfigFuzz, MutatedConfigurationsFailCleanlyOrFlyFinite) {
  const unsigned seed = env_unsigned("SMC_FUZZ_SEED", std::random_device{}());
  const unsigned seconds = env_unsigned("SMC_FUZZ_SECONDS", 20);
  std::cout << "config fuzz: seed " << seed << " (SMC_FUZZ_SEED=" << seed << " replays it), "
            << seconds << " s" << std::endl;
  PluginSearchPath path;
  path.folders = {SMC_REAL_PLUGIN_DIR};
  const std::vector<Seed> seeds = corpus();
  ASSERT_GT(seeds.size(), 10u);
  Mutator mutator(seed);
  std::mt19937 choose(seed ^ 0x9e3779b9u);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  long cases = 0, refused = 0, flown = 0, diverged = 0;
  // Each seed unmutated first, then mutants until the deadline.
  for (std::size_t i = 0; std::chrono::steady_clock::now() < deadline || i < seeds.size(); ++i) {
    const Seed& base = seeds[i < seeds.size() ? i : choose() % seeds.size()];
    const std::string text = i < seeds.size() ? base.text : mutator.mutate(base.text);
    const std::string source = "<fuzz " + base.name + " #" + std::to_string(i) + ">";
    ++cases;
    try {
      compose::Config config =
          compose::Config::from_string(text, source, fs::path(SMC_PROJECT_DIR) / "plants");
      // Keep every flight short: the limits themselves are under test here.
      config.apply_override("simulation.max_steps=20000");
      config.apply_override("simulation.max_memory_mb=64");
      const compose::SimulationJob job = compose::prepare_simulation(config, path);
      const SimulationResult result = compose::run_simulation(job);
      ++flown;
      if (result.outcome != Outcome::kCompleted) {
        ++diverged;
        EXPECT_FALSE(result.message.empty()) << source << "\n" << text;
      }
      std::string where;
      const nlohmann::json metrics = report::metrics_json(result.metrics);
      EXPECT_TRUE(all_finite(metrics, where))
          << source << ": metric " << where << " is not finite\n"
          << text;
      (void)report::summary_json(job, result);
    } catch (const ConfigError& e) {
      ++refused;
      const std::string what = e.what();
      EXPECT_TRUE(what.rfind(source, 0) == 0 || what.rfind("--set ", 0) == 0)
          << "a configuration error without its location: " << what << "\n"
          << text;
    } catch (const Error& e) {
      ++refused;
      EXPECT_GT(std::string(e.what()).size(), 10u) << text;
    } catch (const std::exception& e) {
      ADD_FAILURE() << source << ": not an smc error (an internal error): " << e.what() << "\n"
                    << text;
    }
    if (::testing::Test::HasFailure()) break;  // Report the first finding only.
  }
  std::cout << "config fuzz: " << cases << " cases, " << refused << " refused, " << flown
            << " flown (" << diverged << " did not complete)" << std::endl;
  EXPECT_GT(cases, static_cast<long>(seeds.size()));
}

}  // namespace config_fuzz_test
}  // namespace
}  // namespace smc
