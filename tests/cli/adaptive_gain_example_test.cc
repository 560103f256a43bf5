// The shipped example of the adaptive switching gain (plants/linear/examples/adaptive_gain.toml),
// end to end: `smc simulate` flies a gain that settles within 20% of what the load needs (read
// back from the commanded input, as the manual says), and `smc compare` measures the input's
// chatter at least 2x lower than the fixed gain at the load's bound, at the same tracking IAE,
// on every load of the grid.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <support/run_command.h>
#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace smc {
namespace {
namespace adaptive_gain_example_test {

using test::run_smc;
using test::sh;
using test::TempDir;

const std::string kExample = std::string(SMC_PLANTS_DIR) + "/linear/examples/adaptive_gain.toml";

// The example's load and the bound its fixed gain is given, in newtons (see the file).
constexpr double kLoad = 0.5;
constexpr double kBound = 1.5;

TEST(AdaptiveGainExample, TheGainSettlesWhereTheLoadNeedsIt) {
  const test::CommandResult design = run_smc("design " + sh(kExample) + " --json");
  ASSERT_EQ(design.exit_code, 0) << design.err;
  const nlohmann::json d = nlohmann::json::parse(design.out);
  ASSERT_EQ(d["reaching_law"], "adaptive_gain");
  // G B = B2 for this designer (smc design: "G = [K I] T, G B = B2"), one input.
  const double GB = d["B2"][0][0].get<double>();
  const double L_x = d["L"][0][0].get<double>(), L_v = d["L"][0][1].get<double>();
  // The ceiling k_max = |G B| times the bound is worth the bound at the actuator.
  EXPECT_NEAR(d["switching_peak"]["F"].get<double>(), kBound, 1e-12);

  TempDir dir;
  const test::CommandResult sim =
      run_smc("simulate " + sh(kExample) + " --out " + sh(dir.path() / "run"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  // t, x, v, F, s1, ref_x, actual_F. With the relay, |ψ| = K and u = L x + (G B)⁻¹ ψ (no
  // feedforward for this plant: F_F = 0), so K = |G B (F − L x)| wherever s ≠ 0.
  std::istringstream csv(test::read_file(dir.path() / "run" / "trajectory.csv"));
  std::string line;
  std::getline(csv, line);
  ASSERT_EQ(line, "t,x,v,F,s1,ref_x,actual_F");
  const double level = std::abs(GB * kLoad);
  double low = 1e300, high = 0.0;
  long samples = 0;
  while (std::getline(csv, line)) {
    std::vector<double> row;
    std::istringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) row.push_back(std::stod(field));
    ASSERT_EQ(row.size(), 7u);
    if (row[0] < 5.0 || row[4] == 0.0) continue;
    const double K = std::abs(GB * (row[3] - L_x * row[1] - L_v * row[2]));
    low = std::min(low, K);
    high = std::max(high, K);
    ++samples;
  }
  ASSERT_GT(samples, 10000);
  EXPECT_GT(low, 0.8 * level);
  EXPECT_LT(high, 1.2 * level);
}

TEST(AdaptiveGainExample, CompareMeasuresLessChatterThanTheBoundAtTheSameTracking) {
  TempDir dir;
  const test::CommandResult r =
      run_smc("compare " + sh(kExample) + " --out " + sh(dir.path() / "cmp"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j =
      nlohmann::json::parse(test::read_file(dir.path() / "cmp" / "compare.json"));
  std::map<std::string, std::map<std::string, nlohmann::json>> rows;  // scenario, variant
  for (const auto& row : j["rows"]) {
    rows[row["scenario"].get<std::string>()][row["variant"].get<std::string>()] = row;
  }
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& [scenario, variants] : rows) {
    SCOPED_TRACE(scenario);
    const nlohmann::json& adaptive = variants.at("adaptive_gain");
    const nlohmann::json& bound = variants.at("constant_rate_bound");
    EXPECT_TRUE(adaptive["verdict"]["passed"].get<bool>());
    EXPECT_TRUE(bound["verdict"]["passed"].get<bool>());
    const auto tv = [](const nlohmann::json& row) {
      return row["metrics"]["chatter"]["inputs"]["F"]["total_variation_rate"].get<double>();
    };
    const auto iae = [](const nlohmann::json& row) {
      return row["metrics"]["tracking"]["x"]["iae"].get<double>();
    };
    EXPECT_GE(tv(bound), 2.0 * tv(adaptive));
    EXPECT_NEAR(iae(adaptive) / iae(bound), 1.0, 0.05);
  }
}

}  // namespace adaptive_gain_example_test
}  // namespace
}  // namespace smc
