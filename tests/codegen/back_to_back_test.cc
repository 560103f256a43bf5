// The generated step flown in the loop in place of the library controller, the library's
// computing every sample beside it on the same inputs: on every case `smc reproduce` flies and
// on every reaching law with every smoothing, the commands agree to 1e-13 of each input's peak
// in double (bit for bit, in fact: the generated sums run in the library's order) and to about
// 1e-5 in float, with the same verdict; what cannot be generated is refused by name.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/core/reaching_law.h>
#include <smc/core/smoothing.h>
#include <smc/paper/reproduce.h>

#include <support/sanitized.h>
#include <iomanip>
#include <map>

#include "codegen_support.h"

namespace smc {
namespace {
namespace back_to_back_test {

using codegen::Real;
using ::testing::HasSubstr;
namespace cs = test::codegen_support;

struct Measured {
  double worst = 0.0;
  bool same_verdict = false, library_passed = false;
  long long samples = 0, faults = 0, sides_differ = 0;
};

Measured fly(const compose::SimulationJob& job, Real real) {
  const cs::Generated g = cs::generate(job, real);
  const compose::BackToBackRun run = compose::back_to_back(job, g.folder());
  return {run.report.worst_relative(), run.same_verdict(), run.library_verdict.passed(),
          run.report.samples,          run.report.faults,  run.report.sides_differ};
}

// Single precision, where no sample put the two on different sides of a switching surface:
// 2e-5 of each input's peak where the design passes. The float rounding sits at about 1e-5 and
// moves by a tenth with a change of the design at 1e-13 (a CARE solved another way moved
// exponential + saturation from 9.8e-6 to 1.1e-5), so the bound leaves it a factor of two. In
// flights that do not pass (saturated, unsettled: example 3) the command is a small difference of
// terms a hundred times larger, and float's own rounding of those sums reaches 5e-5. Where the
// state came within rounding of s = 0 and the two took different sides (an exact sgn, or a law
// whose memory integrates the jump: super-twisting's w, the adaptive gain's K), the commands differ
// by the jump from there on in any precision: the verdict must still agree, and such samples stay
// rare.
void expect_float_agrees(const Measured& f, const std::string& what) {
  EXPECT_TRUE(f.same_verdict) << what << " in float";
  EXPECT_EQ(f.faults, 0) << what;
  if (f.sides_differ == 0) {
    EXPECT_LE(f.worst, f.library_passed ? 2e-5 : 5e-5) << what << " in float";
  } else {
    EXPECT_LE(f.sides_differ, f.samples / 50) << what << " in float";
  }
}

void expect_agrees(const compose::SimulationJob& job, const std::string& what) {
  const Measured d = fly(job, Real::kDouble);
  EXPECT_LE(d.worst, 1e-13) << what << " in double";
  EXPECT_EQ(d.sides_differ, 0) << what << " in double";
  EXPECT_TRUE(d.same_verdict) << what << " in double";
  EXPECT_GT(d.samples, 100) << what;
  EXPECT_EQ(d.faults, 0) << what;
  const Measured f = fly(job, Real::kFloat);
  expect_float_agrees(f, what);
  std::cout << std::left << std::setw(44) << what << " double " << std::setw(10) << d.worst
            << " float " << std::setw(10) << f.worst
            << (d.library_passed ? " passes" : " does not pass") << ", " << f.sides_differ << " of "
            << f.samples << " float samples on the other side of s = 0\n";
}

TEST(BackToBack, EveryReproductionCaseAgrees) {
  const paper::Reproduction r = paper::reproduce(test::real_plugins());
  ASSERT_GE(r.cases.size(), 8u);
  for (const paper::ReproductionCase& c : r.cases) {
    SCOPED_TRACE(c.id);
    expect_agrees(c.job, "reproduce " + c.id);
  }
}

// Parameters for each law on the aircraft of example 2 with the nonlinear term on the error
// (so that each flies a real climb). A law added to smc without an entry here fails the test.
const std::map<std::string, std::vector<std::string>>& law_parameters() {
  static const std::map<std::string, std::vector<std::string>> p = {
      {"unit_vector", {"reaching.lambda=[-3.0, -3.0]", "reaching.rho=10"}},
      {"constant_rate", {"reaching.k=2"}},
      {"exponential", {"reaching.k=1", "reaching.q=3"}},
      {"power_rate", {"reaching.k=2", "reaching.alpha=0.5"}},
      {"super_twisting", {"reaching.k1=3", "reaching.k2=3"}},
      {"double_power", {"reaching.k1=2", "reaching.k2=1"}},
      {"adaptive_gain",
       {"reaching.k0=1", "reaching.gamma=20", "reaching.epsilon=0.05", "reaching.k_max=20",
        "reaching.q=3"}},
  };
  return p;
}

const std::map<std::string, std::vector<std::string>>& smoothing_parameters() {
  static const std::map<std::string, std::vector<std::string>> p = {
      {"none", {}},
      {"unit_vector_delta", {"smoothing.delta=0.5"}},
      {"saturation", {"smoothing.delta=0.1"}},
      {"tanh", {"smoothing.delta=0.1"}},
  };
  return p;
}

compose::SimulationJob law_job(const std::string& law, const std::string& smoothing) {
  std::vector<std::string> sets = {
      "reaching.law=\"" + law + "\"", "reaching.nonlinear_on=\"error\"",
      "smoothing.kind=\"" + smoothing + "\"",
      // Under the sanitizers every step costs ten times more.
      test::kSanitized ? "simulation.t_final=2" : "simulation.t_final=15"};
  for (const std::string& s : law_parameters().at(law)) sets.push_back(s);
  for (const std::string& s : smoothing_parameters().at(smoothing)) sets.push_back(s);
  return cs::job(cs::example("aircraft_longitudinal", "example2"), sets,
                 {"reaching.lambda", "reaching.rho", "smoothing.delta"});
}

TEST(BackToBack, EveryLawWithEverySmoothingAgrees) {
  int flown = 0;
  for (const ReachingLawComponent& law : reaching_laws()) {
    const std::string name = law.info.name;
    if (name == "discrete_equivalent") continue;  // Sampled only: refused below.
    ASSERT_TRUE(law_parameters().count(name)) << "give law '" << name << "' parameters here";
    for (const SmoothingComponent& smoothing : smoothings()) {
      const std::string kind = smoothing.info.name;
      ASSERT_TRUE(smoothing_parameters().count(kind)) << "give smoothing '" << kind << "' here";
      SCOPED_TRACE(name + " with " + kind);
      expect_agrees(law_job(name, kind), name + " + " + kind);
      ++flown;
    }
  }
  EXPECT_EQ(flown, static_cast<int>((reaching_laws().size() - 1) * smoothings().size()));
}

// What has no generator is refused by name, with the reason and the fix, and writes nothing.
TEST(BackToBack, WhatIsNotGeneratedIsRefusedByName) {
  const std::string aircraft = "aircraft_longitudinal";
  const struct {
    std::string file;
    std::vector<std::string> sets;
    std::string says;
  } refused[] = {
      {cs::example(aircraft, "sampled_aircraft"), {}, "discretization = \"implicit\""},
      {cs::example(aircraft, "sampled_aircraft"),
       {"reaching.discretization=\"explicit\""},
       "discretization = \"explicit\""},
      {cs::example("maglev", "step_terminal"), {}, "terminal surfaces"},
      {cs::example("maglev", "step_terminal"), {"surface.designer=\"terminal\""}, "terminal"},
      {cs::example(aircraft, "example2"), {"simulation.control_delay=1"}, "control_delay"},
  };
  for (const auto& c : refused) {
    SCOPED_TRACE(c.file);
    const compose::SimulationJob job = cs::job(c.file, c.sets);
    try {
      compose::codegen_spec(job, "test");
      ADD_FAILURE() << "generated what has no generator";
    } catch (const CodegenError& e) {
      EXPECT_EQ(e.kind(), CodegenError::Kind::kNotGenerated);
      EXPECT_THAT(e.what(), HasSubstr(c.says));
      EXPECT_THAT(e.what(), HasSubstr("generate"));  // The fix: what to generate instead.
    }
  }
}

}  // namespace back_to_back_test
}  // namespace
}  // namespace smc
