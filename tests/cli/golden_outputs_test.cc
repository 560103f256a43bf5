// Refactoring guard: `smc reproduce --json` and `smc design --json` on every shipped example give
// the output recorded in tests/data/golden before the components were described by their
// parameters (issue 9), to the last digit. This is not a correctness check (the design and
// reproduction tests compare with the independent reference data); it proves that moving code
// changed no number. Machine-dependent fields (absolute paths) are left out of the comparison.
// One recorded number was changed on purpose since: the pole-placement diagnostic
// `eigenvector_condition` of linear_es_aircraft (3.2262523623919077 → 3.22625236239191, one
// unit in the 15th digit), when complex singular values came to be computed through the real
// embedding [Re −Im; Im Re] instead of a complex Jacobi SVD (a build-time measure).

#include <gtest/gtest.h>

#include <support/run_command.h>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace smc {
namespace {
namespace golden_outputs_test {

namespace fs = std::filesystem;

const fs::path kGolden = fs::path(SMC_TEST_DATA_DIR) / "golden";
const fs::path kPlants = SMC_PLANTS_DIR;

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

// Drops what depends on where the checkout is.
nlohmann::json portable(nlohmann::json j) {
  if (j.contains("plant")) j["plant"].erase("path");
  j.erase("config_source");
  return j;
}

// The first differing path, for a readable failure.
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b,
                             const std::string& path = "") {
  if (a.type() != b.type()) return path + " (type)";
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!b.contains(it.key())) return path + "." + it.key() + " (missing now)";
      const std::string d = first_difference(it.value(), b[it.key()], path + "." + it.key());
      if (!d.empty()) return d;
    }
    for (auto it = b.begin(); it != b.end(); ++it) {
      if (!a.contains(it.key())) return path + "." + it.key() + " (new)";
    }
    return "";
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return path + " (size)";
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string d = first_difference(a[i], b[i], path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : path + ": " + a.dump() + " then, " + b.dump() + " now";
}

TEST(GoldenOutputs, ReproduceJsonIsUnchanged) {
  const test::CommandResult r = test::run_smc("reproduce --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json now = nlohmann::json::parse(r.out);
  const nlohmann::json then = read_json(kGolden / "claims.json");
  EXPECT_EQ(first_difference(then, now), "");
}

TEST(GoldenOutputs, DesignJsonOfEveryShippedExampleIsUnchanged) {
  int compared = 0;
  for (const auto& file : fs::directory_iterator(kGolden / "design")) {
    // <plant>_<example>.json ← plants/<plant>/examples/<example>.toml
    const std::string stem = file.path().stem().string();
    fs::path config;
    for (const auto& plant : fs::directory_iterator(kPlants)) {
      const std::string name = plant.path().filename().string();
      if (stem.rfind(name + "_", 0) == 0) {
        config = plant.path() / "examples" / (stem.substr(name.size() + 1) + ".toml");
      }
    }
    ASSERT_TRUE(fs::exists(config)) << "no example for " << file.path();
    const test::CommandResult r = test::run_smc("design --json '" + config.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << config << ": " << r.err;
    EXPECT_EQ(
        first_difference(portable(read_json(file.path())), portable(nlohmann::json::parse(r.out))),
        "")
        << config;
    ++compared;
  }
  EXPECT_EQ(compared, 7);  // Every shipped example the design command accepts.
}

}  // namespace golden_outputs_test
}  // namespace
}  // namespace smc
