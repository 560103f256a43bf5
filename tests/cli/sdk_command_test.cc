// The plugin-author commands: `smc plugins --check`, `smc new-plant`, and a plugin whose
// derivatives throw in the middle of a simulation.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <support/json_matrix.h>
#include <support/run_command.h>

namespace smc {
namespace {
namespace sdk_command_test {

using test::run_smc;
using test::TempDir;
using ::testing::HasSubstr;

const std::string kFixtures = SMC_FIXTURE_PLUGIN_DIR;

TEST(PluginsCheck, PassesAGoodPluginAndFlagsABrokenOneWithExitStatusOne) {
  const auto good =
      run_smc("plugins --check '" + kFixtures + "/good_plant.so' aircraft_longitudinal");
  EXPECT_EQ(good.exit_code, 0) << good.out << good.err;
  EXPECT_THAT(good.out, HasSubstr("PASS  linear model vs derivatives"));
  const auto bad = run_smc("plugins --check '" + kFixtures + "/inconsistent_model.so'");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.out, HasSubstr("FAIL  linear model vs derivatives: A(x2, x1) is off by 3"));
  const auto json = run_smc("plugins --json --check '" + kFixtures + "/inconsistent_model.so'");
  const nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_FALSE(j[0]["passed"].get<bool>());
  const auto missing = run_smc("plugins --check no_such_plant");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.out, HasSubstr("no plant named 'no_such_plant'"));
}

TEST(NewPlant, WritesARenamedTemplateAndRefusesBadNamesAndFolders) {
  TempDir tmp;
  const auto dir = tmp.path() / "tank";
  const auto r = run_smc("new-plant quad_tank '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string source = test::read_file(dir / "quad_tank.cc");
  EXPECT_THAT(source, HasSubstr("class QuadTank final : public smc::Plant"));
  EXPECT_THAT(source, HasSubstr("info.name = \"quad_tank\";"));
  EXPECT_THAT(source, HasSubstr("SMC_REGISTER_PLANT(QuadTank)"));
  EXPECT_THAT(test::read_file(dir / "CMakeLists.txt"),
              HasSubstr("smc_add_plant_plugin(quad_tank quad_tank.cc)"));
  EXPECT_TRUE(std::filesystem::exists(dir / "test" / "quad_tank_test.cc"));
  EXPECT_THAT(test::read_file(dir / "example.toml"), HasSubstr("plugin = \"quad_tank\""));
  const auto again = run_smc("new-plant quad_tank '" + dir.string() + "'");
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_THAT(again.err, HasSubstr("is not empty; give --force to replace it"));
  const auto forced = run_smc("new-plant quad_tank '" + dir.string() + "' --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.err;  // The message's advice works.
  EXPECT_TRUE(std::filesystem::exists(dir / "quad_tank.cc"));
  const auto bad = run_smc("new-plant Quad-Tank '" + (tmp.path() / "x").string() + "'");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.err, HasSubstr("must be a lower-case identifier"));
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "x"));
}

TEST(Simulate, APluginThatThrowsEndsTheRunWithItsMessageAndTheTime) {
  // x1 = 1 - e^{-t}-like rise under a step to 0.8: it leaves the plugin's table at |x1| = 0.5.
  TempDir tmp;
  const auto config =
      tmp.write("throws.toml", "[plant]\nplugin = \"" + kFixtures +
                                   "/throwing_derivatives.so\"\n"
                                   "[surface]\ndesigner = \"pole_placement\"\npoles = [-2.0]\n"
                                   "[reaching]\nlambda = [-4.0]\nrho = 1.0\n"
                                   "[smoothing]\ndelta = 0.1\n"
                                   "[reference]\noutput = \"x1\"\nkind = \"step\"\nvalue = 0.8\n"
                                   "[simulation]\nt_final = 5.0\n");
  const auto out = tmp.path() / "run";
  const auto r = run_smc("simulate '" + config.string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_THAT(r.out, HasSubstr("plant 'throwing_derivatives' failed at t = "));
  EXPECT_THAT(r.out, HasSubstr("x1 left the aerodynamic table [-0.5, 0.5]"));
  const nlohmann::json s = nlohmann::json::parse(test::read_file(out / "summary.json"));
  EXPECT_EQ(s["outcome"], "plant_error");
  EXPECT_GT(s["t_end"].get<double>(), 0.0);
  EXPECT_LT(s["t_end"].get<double>(), 5.0);

  // In a batch, the other runs go on: each has its folder, the good one flew to the end.
  const auto batch = tmp.path() / "batch";
  const auto b = run_smc("simulate '" + config.string() + "' '" + SMC_EXAMPLES_DIR +
                         "/example1.toml' --out '" + batch.string() + "'");
  EXPECT_EQ(b.exit_code, 4) << b.err;
  const nlohmann::json failed =
      nlohmann::json::parse(test::read_file(batch / "throws" / "summary.json"));
  const nlohmann::json flown =
      nlohmann::json::parse(test::read_file(batch / "example1" / "summary.json"));
  EXPECT_EQ(failed["outcome"], "plant_error");
  EXPECT_TRUE(flown["settled"].get<bool>());
  EXPECT_EQ(flown["t_end"].get<double>(), 10.0);
}

}  // namespace sdk_command_test
}  // namespace
}  // namespace smc
