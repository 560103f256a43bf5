// `smc trim` end to end on temporary configurations: the maglev's equilibrium and model
// against their closed forms, the inverted pendulum's two equilibria from their start guesses,
// and every refusal (which `smc design` and `smc simulate` share).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <support/json_matrix.h>
#include <support/run_command.h>
#include <cmath>
#include <numbers>
#include <string>

namespace smc {
namespace {
namespace trim_command_test {

using test::rel_error;
using test::run_smc;
using test::sh;
using test::TempDir;
using test::to_matrix;
using ::testing::HasSubstr;

constexpr double kMass = 0.068, kForce = 3.27e-5, kGravity = 9.81;

const std::string kMaglev = "[plant]\nplugin = \"maglev\"\n";

// What `smc design` and `smc simulate` need besides the plant (plants/maglev/examples/hold.toml).
const std::string kDesign = R"(
[surface]
designer = "lqr"
Q = [[1e5, 0.0], [0.0, 1.0]]

[reaching]
law = "exponential"
k = [1.0]
q = [20.0]

[smoothing]
kind = "saturation"
delta = 0.05

[simulation]
t_final = 0.1
dt = 1e-4
control_period = 0.002
)";

nlohmann::json trim_json(const TempDir& tmp, const std::string& toml) {
  const auto file = tmp.write("trim.toml", toml);
  const test::CommandResult r = run_smc("trim --json " + sh(file));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

// The message of a refusal of `smc <command>` on `toml`, which must exit non-zero and say
// nothing on standard output.
std::string refusal(const TempDir& tmp, const std::string& toml,
                    const std::string& command = "trim") {
  const auto file = tmp.write("bad.toml", toml);
  std::string args = command + " " + sh(file);
  if (command == "simulate") args += " --out " + sh(tmp.path() / "out");
  const test::CommandResult r = run_smc(args);
  EXPECT_NE(r.exit_code, 0) << command << " accepted:\n" << toml << "\n" << r.out;
  EXPECT_TRUE(r.out.empty()) << r.out;
  return r.err;
}

TEST(TrimCommand, MaglevCurrentAndModelMatchTheClosedForms) {
  TempDir tmp;
  const double x = 0.012;
  const nlohmann::json j = trim_json(tmp, kMaglev + "[plant.trim]\ngap = 0.012\n");
  ASSERT_TRUE(j.contains("u")) << j.dump(2);
  const double i_star = x * std::sqrt(kMass * kGravity / kForce);
  EXPECT_LE(std::abs(j["u"]["current"].get<double>() - i_star), 1e-10 * i_star);
  EXPECT_EQ(j["x"]["gap"].get<double>(), x);
  EXPECT_LE(std::abs(j["x"]["velocity"].get<double>()), 1e-12);
  EXPECT_TRUE(j["trimmed"].get<bool>());
  EXPECT_EQ(j["plant"], "maglev");
  // A = [[0, 1], [2 g / x, 0]], B = [[0], [-2 g / i*]] (the force k i² / x² balances m g).
  const Eigen::MatrixXd A{{0.0, 1.0}, {2.0 * kGravity / x, 0.0}};
  const Eigen::MatrixXd B{{0.0}, {-2.0 * kGravity / i_star}};
  const Eigen::MatrixXd A_got = to_matrix(j["A"]);
  const Eigen::MatrixXd B_got = to_matrix(j["B"]);
  ASSERT_EQ(A_got.rows(), 2);
  ASSERT_EQ(A_got.cols(), 2);
  ASSERT_EQ(B_got.rows(), 2);
  ASSERT_EQ(B_got.cols(), 1);
  EXPECT_LT(rel_error(A_got, A), 1e-6) << A_got;
  EXPECT_LT(rel_error(B_got, B), 1e-6) << B_got;
  EXPECT_LE(std::abs(A_got(0, 0)), 1e-6 * A.norm());
  EXPECT_LE(std::abs(A_got(1, 1)), 1e-6 * A.norm());
  EXPECT_LE(std::abs(A_got(0, 1) - 1.0), 1e-6);
  EXPECT_LE(std::abs(A_got(1, 0) - A(1, 0)), 1e-6 * A(1, 0));
  EXPECT_LE(std::abs(B_got(1, 0) - B(1, 0)), 1e-6 * std::abs(B(1, 0)));
  EXPECT_LE(std::abs(B_got(0, 0)), 1e-6 * std::abs(B(1, 0)));
}

TEST(TrimCommand, InvertedPendulumFindsTheEquilibriumNearItsStart) {
  TempDir tmp;
  const std::string base = "[plant]\nplugin = \"inverted_pendulum\"\n[plant.trim]\nx = 0.0\n";
  {
    const nlohmann::json j = trim_json(tmp, base + "[plant.trim.start]\ntheta = 3.0\n");
    ASSERT_TRUE(j.contains("x")) << j.dump(2);
    EXPECT_NEAR(j["x"]["theta"].get<double>(), std::numbers::pi, 1e-9);
    EXPECT_NEAR(j["u"]["F"].get<double>(), 0.0, 1e-9);
    EXPECT_EQ(j["x"]["x"].get<double>(), 0.0);
    EXPECT_NEAR(j["x"]["x_dot"].get<double>(), 0.0, 1e-9);
    EXPECT_NEAR(j["x"]["theta_dot"].get<double>(), 0.0, 1e-9);
  }
  {
    const nlohmann::json j = trim_json(tmp, base + "[plant.trim.start]\ntheta = 0.3\n");
    ASSERT_TRUE(j.contains("x")) << j.dump(2);
    EXPECT_NEAR(j["x"]["theta"].get<double>(), 0.0, 1e-9);
    EXPECT_NEAR(j["u"]["F"].get<double>(), 0.0, 1e-9);
  }
}

TEST(TrimCommand, AnUnknownTrimVariableIsNamedWithTheNearest) {
  TempDir tmp;
  const std::string err = refusal(tmp, kMaglev + "[plant.trim]\ngapp = 0.01\n");
  EXPECT_THAT(err, HasSubstr("'gapp'"));
  EXPECT_THAT(err, HasSubstr("[plant.trim]"));
  EXPECT_THAT(err, HasSubstr("did you mean 'gap'"));
}

TEST(TrimCommand, FixingEveryUnknownSaysHowManyToFree) {
  TempDir tmp;
  const std::string err =
      refusal(tmp, kMaglev + "[plant.trim]\ngap = 0.01\nvelocity = 0.0\ncurrent = 1.5\n");
  EXPECT_THAT(err, HasSubstr("[plant.trim]"));
  EXPECT_THAT(err, HasSubstr("free 2"));
}

TEST(TrimCommand, FixingNoneSaysToFixOneMore) {
  TempDir tmp;
  for (const std::string& trim :
       {std::string("[plant.trim]\n"), std::string("[plant.trim]\nstart = { current = 1.0 }\n")}) {
    const std::string err = refusal(tmp, kMaglev + trim);
    EXPECT_THAT(err, HasSubstr("[plant.trim]")) << trim;
    EXPECT_THAT(err, HasSubstr("fix 1 more")) << trim;
  }
}

TEST(TrimCommand, AGapWhoseCurrentExceedsTheLimitNamesTheCurrentAndTheLimit) {
  // i* = 0.05 sqrt(m g / k) = 7.14 A > current_max = 3 A.
  TempDir tmp;
  const std::string err = refusal(tmp, kMaglev + "[plant.trim]\ngap = 0.05\n");
  EXPECT_THAT(err, HasSubstr("[plant.trim]"));
  EXPECT_THAT(err, HasSubstr("current"));
  EXPECT_THAT(err, HasSubstr("limit"));
  EXPECT_THAT(err, HasSubstr("[0, 3]"));  // current_max, as the trim's input-limit message gives it
  // The plant clamps the current: the need is extrapolated along the equilibria from 8 mm, on
  // which i* is linear in the gap (exact), and the limit is reached at 3 / sqrt(m g / k).
  EXPECT_THAT(err, HasSubstr("needs about 'current' = 7.14 A"));
  const std::size_t at = err.find("reaches 'current' = 3 A at gap = ");
  ASSERT_NE(at, std::string::npos) << err;
  const double gap = std::stod(err.substr(at + 33));
  EXPECT_NEAR(gap, 3.0 / std::sqrt(kMass * kGravity / kForce), 1e-6);  // 6 digits printed
}

TEST(TrimCommand, ScheduleRefusals) {
  TempDir tmp;
  const std::string base = kMaglev + "[plant.trim]\ngap = 0.01\n[schedule]\n";
  EXPECT_THAT(refusal(tmp, base + "variable = \"gap\"\npoints = [{ gap = 0.01 }]\n"),
              HasSubstr("at least two"));
  {
    const std::string err =
        refusal(tmp, base + "variable = \"gap\"\npoints = [{ gap = 0.012 }, { gap = 0.008 }]\n");
    EXPECT_THAT(err, HasSubstr("sort"));
    EXPECT_THAT(err, HasSubstr("point 2"));
  }
  {
    const std::string err =
        refusal(tmp, base + "variable = \"gapp\"\npoints = [{ gap = 0.008 }, { gap = 0.012 }]\n");
    EXPECT_THAT(err, HasSubstr("'gapp'"));
    EXPECT_THAT(err, HasSubstr("did you mean 'gap'"));
  }
}

TEST(TrimCommand, NothingToTrim) {
  TempDir tmp;
  EXPECT_THAT(refusal(tmp, kMaglev), HasSubstr("nothing to trim"));
}

TEST(TrimCommand, DesignAndSimulateRefuseWithTheSameMessage) {
  TempDir tmp;
  const std::string unsorted =
      kMaglev + "[plant.trim]\ngap = 0.01\n" + kDesign +
      "[schedule]\nvariable = \"gap\"\npoints = [{ gap = 0.012 }, { gap = 0.008 }]\n";
  const std::string unknown = kMaglev + "[plant.trim]\ngapp = 0.01\n" + kDesign;
  for (const std::string& toml : {unsorted, unknown}) {
    const std::string by_trim = refusal(tmp, toml, "trim");
    ASSERT_FALSE(by_trim.empty());
    EXPECT_EQ(refusal(tmp, toml, "design"), by_trim);
    EXPECT_EQ(refusal(tmp, toml, "simulate"), by_trim);
    EXPECT_FALSE(std::filesystem::exists(tmp.path() / "out"));
  }
  // The configuration itself is sound: sorted, it designs.
  const auto file = tmp.write(
      "good.toml", kMaglev + "[plant.trim]\ngap = 0.01\n" + kDesign +
                       "[schedule]\nvariable = \"gap\"\npoints = [{ gap = 0.008 }, { gap = 0.012 "
                       "}]\n");
  const test::CommandResult r = run_smc("design " + sh(file));
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace trim_command_test
}  // namespace
}  // namespace smc
