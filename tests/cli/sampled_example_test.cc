// The sampled-loop example, plants/aircraft_longitudinal/examples/sampled_aircraft.toml, through
// `smc simulate`, `smc design --json` and `smc compare`: the implicit unit-vector law with no
// boundary layer holds s = 0 to 1e-12 on the nominal aircraft at 10 and 20 ms and meets the
// paper's requirements, where the emulated law at the same period chatters at the sample rate;
// discrete surfaces put their sampled poles where asked; and every combination the sampled
// laws do not take is refused by name with a non-zero exit.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <support/run_command.h>
#include <cmath>
#include <complex>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace smc {
namespace {
namespace sampled_example_test {

using ::testing::HasSubstr;

const std::string kExample =
    std::string(SMC_PLANTS_DIR) + "/aircraft_longitudinal/examples/sampled_aircraft.toml";

struct Flight {
  nlohmann::json summary;
  double max_s_after = 0.0;  // max |s_i| from t = 7 s on (the ramp holds from 4 s).
};

Flight fly(const std::string& sets) {
  const test::TempDir tmp;
  const auto out = tmp.path() / "o";
  const test::CommandResult r =
      test::run_smc("simulate " + test::sh(kExample) + sets + " --out " + test::sh(out));
  EXPECT_FALSE(r.out.empty()) << r.err;
  Flight f;
  std::ifstream summary(out / "summary.json");
  f.summary = nlohmann::json::parse(summary);
  std::ifstream csv(out / "trajectory.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> columns;
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) columns.push_back(c);
  std::vector<std::size_t> s_columns;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == "s1" || columns[i] == "s2") s_columns.push_back(i);
  }
  EXPECT_EQ(s_columns.size(), 2u);
  while (std::getline(csv, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) row.push_back(std::stod(c));
    if (row[0] < 7.0) continue;
    for (const std::size_t i : s_columns) f.max_s_after = std::max(f.max_s_after, std::abs(row[i]));
  }
  return f;
}

double elevator_tv(const Flight& f) {
  return f.summary["metrics"]["chatter"]["inputs"]["dE_cmd"]["total_variation_rate"].get<double>();
}

TEST(SampledExample, TheImplicitLawSlidesExactlyAndMeetsThePapersRequirements) {
  for (const double T : {0.01, 0.02}) {
    SCOPED_TRACE("T = " + std::to_string(T));
    const std::string period = " --set simulation.control_period=" + std::to_string(T);
    const Flight implicit = fly(period);
    EXPECT_TRUE(implicit.summary["verdict"]["passed"].get<bool>()) << implicit.summary["verdict"];
    EXPECT_LE(implicit.max_s_after, 1e-12);
    for (const char* s : {"s1", "s2"}) {
      EXPECT_EQ(implicit.summary["metrics"]["chatter"]["sliding"][s]["sign_switch_rate"], 0.0);
    }
    // The same law emulated at the same period, no boundary layer: s switches sign at every
    // sample, and the elevator command's total variation is a thousand times larger.
    const Flight emulated = fly(period + " --set reaching.discretization='\"emulated\"'");
    for (const char* s : {"s1", "s2"}) {
      EXPECT_GT(
          emulated.summary["metrics"]["chatter"]["sliding"][s]["sign_switch_rate"].get<double>(),
          0.9 / T);
    }
    EXPECT_GT(elevator_tv(emulated), 100.0 * elevator_tv(implicit));
  }
}

// The shipped grid: the implicit law ranks first by the elevator's chatter on its worst
// scenario, with a hundredth of the emulated law's, and is the only one that settles on the
// weaker elevator; every variant is designed once on the nominal model.
TEST(SampledExample, TheCompareGridRanksTheImplicitLawFirst) {
  const test::TempDir tmp;
  const test::CommandResult r =
      test::run_smc("compare " + test::sh(kExample) + " --out " + test::sh(tmp.path() / "c"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(tmp.path() / "c" / "compare.json");
  const nlohmann::json c = nlohmann::json::parse(in);
  ASSERT_EQ(c["rows"].size(), 20u);
  EXPECT_EQ(c["ranking"][0]["variant"], "implicit");
  std::map<std::string, double> worst_tv;
  std::map<std::string, int> settled_weak;
  for (const auto& row : c["rows"]) {
    EXPECT_EQ(row["design"], "nominal");
    const std::string v = row["variant"];
    const double tv = row["metrics"]["chatter"]["inputs"]["dE_cmd"]["total_variation_rate"];
    worst_tv[v] = std::max(worst_tv[v], tv);
    if (row["scenario"].get<std::string>().find("dB25") != std::string::npos) {
      settled_weak[v] += row["verdict"]["settled"].get<bool>();
    }
  }
  EXPECT_LT(100.0 * worst_tv["implicit"], worst_tv["emulated"]);
  EXPECT_EQ(settled_weak["implicit"], 2);
  EXPECT_EQ(settled_weak["emulated"] + settled_weak["emulated_delta0.5"], 0);
}

TEST(SampledExample, DiscreteSurfacesPlaceTheirSampledPoles) {
  const double T = 0.01;
  // LQR on the sampled model: its poles inside the unit circle, and the continuous sliding
  // motion on that surface close to e^(z T)'s logarithms (the same motion, sampled).
  const test::CommandResult lqr =
      test::run_smc("design --json " + test::sh(kExample) + " --set surface.domain='\"discrete\"'");
  ASSERT_EQ(lqr.exit_code, 0) << lqr.err;
  const nlohmann::json d = nlohmann::json::parse(lqr.out);
  EXPECT_EQ(d["discrete_surface"]["sample_period"].get<double>(), T);
  // How the law is flown, with the implicit step's bound: Lambda3* = -3 I makes P1 = I / 6,
  // cond(P1^2) = 1, so 64 + log2(1).
  EXPECT_EQ(d["discretization"]["kind"], "implicit");
  EXPECT_EQ(d["discretization"]["control_period"].get<double>(), T);
  EXPECT_EQ(d["discretization"]["implicit_iteration_bound"], 64);
  EXPECT_TRUE(d["discretization"]["predict_disturbance"].get<bool>());
  const auto& z = d["discrete_surface"]["sliding_poles"];
  ASSERT_EQ(z.size(), 6u);
  for (const auto& pole : z) {
    EXPECT_LT(std::abs(std::complex<double>(pole[0].get<double>(), pole[1].get<double>())), 1.0);
  }
  // Pole placement: the sampled poles are exactly e^(p T) of the requested p.
  const std::string poles = "[-9.5, [-5.4, 8.3], -4.9, [-2.8, 3.3]]";
  const test::CommandResult placed = test::run_smc(
      "design --json " + test::sh(kExample) +
      " --unset surface --set surface.designer='\"pole_placement\"' --set 'surface.poles=" + poles +
      "' --set surface.domain='\"discrete\"'");
  ASSERT_EQ(placed.exit_code, 0) << placed.err;
  const nlohmann::json p = nlohmann::json::parse(placed.out);
  std::vector<std::complex<double>> want;
  for (const std::complex<double> s : {std::complex<double>(-9.5, 0),
                                       {-5.4, 8.3},
                                       {-5.4, -8.3},
                                       {-4.9, 0},
                                       {-2.8, 3.3},
                                       {-2.8, -3.3}}) {
    want.push_back(std::exp(s * T));
  }
  for (const auto& pole : p["discrete_surface"]["sliding_poles"]) {
    const std::complex<double> got(pole[0].get<double>(), pole[1].get<double>());
    double nearest = 1e300;
    for (const std::complex<double>& w : want) nearest = std::min(nearest, std::abs(got - w));
    EXPECT_LT(nearest, 1e-9) << got;
  }
}

TEST(SampledExample, RefusesWhatTheSampledLawsDoNotTake) {
  struct Case {
    std::string sets, words;
  };
  for (const Case& c : std::vector<Case>{
           {" --set smoothing.kind='\"unit_vector_delta\"' --set smoothing.delta=0.5",
            "smoothing.delta: the implicit law solves the sign exactly"},
           {" --unset reaching --set reaching.law='\"power_rate\"' --set reaching.k=1 "
            "--set reaching.alpha=0.5 --set reaching.discretization='\"implicit\"'",
            "has no form for the 'power_rate' law"},
           {" --unset reaching --set reaching.law='\"discrete_equivalent\"'",
            "defined on the sampled model only"},
           {" --set reaching.discretization='\"implict\"'", "did you mean 'implicit'"},
           {" --set surface.domain='\"discreet\"'", "did you mean 'discrete'"},
           {" --set simulation.control_delay=1.5", "simulation.control_delay: must be a whole"},
           {" --set simulation.control_delay=-1", "simulation.control_delay: must be a whole"},
           {" --set reaching.nonlinear_on='\"state\"'", "does not apply to a law on the sampled"},
           {" --set reaching.predict_disturbance=3", "reaching.predict_disturbance"},
       }) {
    SCOPED_TRACE(c.sets);
    const test::CommandResult r = test::run_smc("simulate " + test::sh(kExample) + c.sets);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_THAT(r.err, HasSubstr(c.words));
  }
  const test::CommandResult r = test::run_smc(
      "design " +
      test::sh(std::string(SMC_PLANTS_DIR) + "/linear/examples/es_aircraft_eigenstructure.toml") +
      " --set surface.domain='\"discrete\"'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("surface.domain: \"discrete\": the 'eigenstructure' designer has no "
                               "discrete-time design"));
}

// Integral action wraps a sampled law as it wraps an emulated one: on the flexible-joint arm
// (gravity unmodelled), with no boundary layer, the implicit law settles on the 1 rad step
// with no offset, where the emulated one leaves the motor chattering.
TEST(SampledExample, IntegralActionWrapsTheImplicitLaw) {
  const std::string integral =
      test::sh(std::string(SMC_PLANTS_DIR) + "/flexible_joint/examples/integral.toml") +
      " --set smoothing.kind='\"none\"' --unset smoothing.delta --json";
  const test::CommandResult implicit =
      test::run_smc("simulate " + integral + " --set reaching.discretization='\"implicit\"'");
  ASSERT_EQ(implicit.exit_code, 0) << implicit.err;
  const nlohmann::json i = nlohmann::json::parse(implicit.out);
  EXPECT_TRUE(i["verdict"]["settled"].get<bool>());
  EXPECT_LT(std::abs(i["metrics"]["tracking"]["q1"]["final"].get<double>()), 1e-9);
  const test::CommandResult emulated = test::run_smc("simulate " + integral);
  ASSERT_FALSE(emulated.out.empty()) << emulated.err;
  EXPECT_FALSE(nlohmann::json::parse(emulated.out)["verdict"]["settled"].get<bool>());
}

// One computation delay, predicted by the sampled law: still no switching after reaching, and
// the requirements met; the emulated law, one sample late, is not helped.
TEST(SampledExample, AComputationDelayIsPredicted) {
  const Flight late = fly(" --set simulation.control_delay=1");
  EXPECT_TRUE(late.summary["verdict"]["passed"].get<bool>()) << late.summary["verdict"];
  EXPECT_LE(late.max_s_after, 1e-12);
}

}  // namespace sampled_example_test
}  // namespace
}  // namespace smc
