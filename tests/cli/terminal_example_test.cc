// The nonsingular terminal surface's shipped example, plants/maglev/examples/step_terminal.toml,
// through `smc design --json`, `smc simulate` and the refusals: the linear-equivalent surface is
// v + beta e = 0 (G ∝ [beta, 1] on [gap, velocity], pole −beta), the step settles, and a
// schedule, integral action or integral sliding are refused by name with a non-zero exit.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <support/run_command.h>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace smc {
namespace {
namespace terminal_example_test {

using ::testing::HasSubstr;

const std::string kExample = std::string(SMC_PLANTS_DIR) + "/maglev/examples/step_terminal.toml";

TEST(TerminalExample, DesignsTheLinearEquivalentSurface) {
  const test::CommandResult r = test::run_smc("design --json " + test::sh(kExample));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json got = nlohmann::json::parse(r.out);
  EXPECT_EQ(got["surface"]["designer"], "nonsingular_terminal");
  EXPECT_EQ(got["terminal"]["positions"], nlohmann::json::array({"gap"}));
  const double beta = got["terminal"]["beta"][0].get<double>();
  const auto& G = got["G"][0];
  // Sign-free: the ratio of G's entries is beta whatever the normalization.
  EXPECT_NEAR(G[0].get<double>() / G[1].get<double>(), beta, 1e-12 * beta);
  EXPECT_NEAR(got["sliding_poles"][0][0].get<double>(), -beta, 1e-12 * beta);
}

TEST(TerminalExample, SettlesOnTheStep) {
  const test::TempDir tmp;
  const test::CommandResult r =
      test::run_smc("simulate " + test::sh(kExample) + " --out " + test::sh(tmp.path() / "o"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("completed, settled"));
  EXPECT_THAT(r.out, HasSubstr("nonsingular terminal surface"));
}

// The linear-equivalent gains are the same for both kinds, any p and q, and pole placement at
// -beta: the design fingerprint must still tell the flights apart.
TEST(TerminalExample, TheFingerprintTellsTheSurfacesApart) {
  std::set<std::string> prints;
  for (const std::string& set :
       {std::string(), std::string(" --set surface.designer='\"terminal\"'"),
        std::string(" --set surface.p=7 --set surface.q=5"),
        std::string(" --unset surface --set surface.designer='\"pole_placement\"' "
                    "--set surface.poles=[-3.4]")}) {
    const test::CommandResult r = test::run_smc("simulate --json " + test::sh(kExample) + set);
    // (The plain terminal surface does not settle: a non-zero exit with its summary.)
    ASSERT_FALSE(r.out.empty()) << r.err;
    prints.insert(nlohmann::json::parse(r.out)["design_fingerprint"].get<std::string>());
  }
  EXPECT_EQ(prints.size(), 4u);
}

TEST(TerminalExample, RefusesWhatItDoesNotCombineWith) {
  struct Case {
    std::string args, words;
  };
  const std::string scheduled =
      test::sh(std::string(SMC_PLANTS_DIR) + "/maglev/examples/large_range_scheduled.toml");
  for (const Case& c : std::vector<Case>{
           {test::sh(kExample) + " --set surface.integral=true", "surface.integral: does not"},
           {test::sh(kExample) + " --set surface.integral_sliding=true", "integral_sliding"},
           {test::sh(kExample) +
                " --unset reaching --set reaching.law='\"super_twisting\"' --set reaching.k1=1 "
                "--set reaching.k2=2",
            "does not combine with the super_twisting law"},
           {test::sh(kExample) + " --set reaching.nonlinear_on='\"state\"'",
            "reaching.nonlinear_on: \"state\" does not apply"},
           {test::sh(std::string(SMC_PLANTS_DIR) + "/linear/examples/es_aircraft_ism.toml") +
                " --set reaching.nonlinear_on='\"state\"'",
            "does not apply to integral sliding mode"},
           {scheduled + " --unset surface --set surface.designer='\"nonsingular_terminal\"'",
            "has no gain schedule"}}) {
    const test::CommandResult r = test::run_smc("simulate " + c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_THAT(r.err, HasSubstr(c.words)) << c.args;
  }
}

}  // namespace terminal_example_test
}  // namespace
}  // namespace smc
