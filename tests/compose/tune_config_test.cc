// tune_config.cc: [tune] read into a tuning problem (tune_config.h) on the shipped
// tune_example2.toml and on small texts: the values are the text's, the defaults are the
// documented ones, and every refusal is located at the key the text gives.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/compose/simulate_config.h>
#include <smc/compose/tune_config.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "support/expect.h"
#include "support/toml_at.h"

namespace smc {
namespace {
namespace compose_tune_config_test {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Whether `message` is located at `at` ("source:L:C", toml_at()): "source:L:C: ...".
bool located(const std::string& message, const std::string& at) {
  return message.find(at + ": ") != std::string::npos;
}

const std::filesystem::path kExample =
    std::filesystem::path(SMC_PROJECT_DIR) / "plants/aircraft_longitudinal/examples";

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

compose::Config parse(const std::string& text) {
  compose::Config c = compose::Config::from_string(text, "<test>", kExample);
  c.apply_override("simulation.t_final=0.2");
  return c;
}

// The run without tuning of tune_example2.toml, prepared once: read_tune takes the plant, the
// tracked outputs and the requirements from it.
const compose::SimulationJob& base() {
  static const compose::SimulationJob job = [] {
    PluginSearchPath path;
    path.folders = {SMC_REAL_PLUGIN_DIR};
    return compose::prepare_simulation(parse(read_text(kExample / "tune_example2.toml")), path);
  }();
  return job;
}

// The aircraft with example 2's reference and requirements, then `tune`.
std::string with_tune(const std::string& tune) {
  return "[plant]\nplugin = \"aircraft_longitudinal\"\n"
         "[reaching]\nlaw = \"unit_vector\"\nlambda = [-3.0, -3.0]\nrho = 10.0\n"
         "[smoothing]\nkind = \"unit_vector_delta\"\ndelta = 0.5\n" +
         tune;
}

const std::string kOneVariable =
    "[[tune.variables]]\nkey = \"reaching.rho\"\nmin = 0.0\nmax = 20.0\n";

std::string refusal(const std::string& text) {
  return test::message_of([&] { (void)compose::read_tune(parse(text), base()); });
}

TEST(ComposeTuneConfig, TheShippedExampleIsReadAsWritten) {
  const compose::Config c = parse(read_text(kExample / "tune_example2.toml"));
  const compose::TuneSetup s = compose::read_tune(c, base());
  ASSERT_EQ(s.spec.variables.size(), 4u);
  const std::vector<std::string> keys = {"reaching.rho", "smoothing.delta", "reaching.lambda[0]",
                                         "reaching.lambda[1]"};
  const std::vector<double> lower = {0.0, 0.01, -12.0, -12.0};
  const std::vector<double> upper = {20.0, 5.0, -0.5, -0.5};
  // Without `start` each starts from its configured value, which lies within its bounds.
  const std::vector<double> configured = {10.0, 0.5, -3.0, -3.0};
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const study::TuneVariable& v = s.spec.variables[i];
    EXPECT_EQ(v.key, keys[i]);
    EXPECT_EQ(v.lower, lower[i]);
    EXPECT_EQ(v.upper, upper[i]);
    ASSERT_TRUE(v.start.has_value()) << v.key;
    EXPECT_EQ(*v.start, configured[i]) << v.key;
    EXPECT_EQ(v.log, i == 1) << v.key;
  }
  EXPECT_EQ(s.spec.optimizer.global, "GN_ISRES");
  EXPECT_EQ(s.spec.optimizer.local, "LN_COBYLA");
  EXPECT_EQ(s.spec.optimizer.global_evaluations, 150);
  EXPECT_EQ(s.spec.optimizer.local_evaluations, 60);
  EXPECT_EQ(s.spec.optimizer.seed, 1u);
  EXPECT_EQ(s.spec.realizations, 32u);
  EXPECT_EQ(s.spec.validation, 20u);
  EXPECT_EQ(s.spec.aggregate, study::Aggregate::kMax);  // The default.
  // Constraints from [requirements].
  EXPECT_EQ(s.constraints_origin, "[requirements]");
  ASSERT_EQ(s.spec.constraints.size(), 2u);
  EXPECT_EQ(s.spec.constraints[0].path, "max_abs_error.h");
  EXPECT_TRUE(s.spec.constraints[0].at_most);
  EXPECT_EQ(s.spec.constraints[0].value, 50.0);
  EXPECT_EQ(s.spec.constraints[1].path, "state_deviation.u.max_abs");
  EXPECT_EQ(s.spec.constraints[1].value, 10.0);
  // No objective given: the default one.
  const std::vector<study::ObjectiveTerm> defaults = compose::default_objective(base().plant.info);
  ASSERT_EQ(s.spec.objective.size(), defaults.size());
  for (std::size_t j = 0; j < defaults.size(); ++j) {
    EXPECT_EQ(s.spec.objective[j].metric, defaults[j].metric);
    EXPECT_EQ(s.spec.objective[j].scale, defaults[j].scale);
  }
  EXPECT_TRUE(contains(s.objective_origin, "default")) << s.objective_origin;
  // The scenarios; a plant parameter perturbs the truth of a nominal study.
  ASSERT_EQ(s.scenarios.size(), 3u);
  EXPECT_EQ(s.scenarios[0].name, "nominal");
  EXPECT_TRUE(s.scenarios[0].set.empty());
  EXPECT_EQ(s.scenarios[1].name, "dB25");
  EXPECT_EQ(s.scenarios[1].where, "tune.scenarios[1]");
  EXPECT_EQ(s.scenarios[1].design, compose::StudyDesign::kNominal);
  ASSERT_EQ(s.scenarios[1].set.size(), 1u);
  ASSERT_TRUE(s.scenarios[1].set.contains("plant.truth.dB_LO"));
  EXPECT_EQ(s.scenarios[1].set["plant.truth.dB_LO"].value<double>(), -0.25);
  EXPECT_EQ(s.scenarios[2].name, "slow_elevator");
  EXPECT_EQ(s.scenarios[2].set["plant.truth.elevator_bandwidth"].value<double>(), 10.0);
  EXPECT_TRUE(s.worst_case.box.empty());
}

TEST(ComposeTuneConfig, TheDefaultObjectiveDividesEachInputsRateByItsRange) {
  PlantInfo info;
  info.input_names = {"a", "b", "c"};
  const double inf = std::numeric_limits<double>::infinity();
  info.input_min = {-1.0, -inf, 0.0};
  info.input_max = {3.0, inf, inf};
  const std::vector<study::ObjectiveTerm> terms = compose::default_objective(info);
  ASSERT_EQ(terms.size(), 3u);
  const std::vector<double> scales = {4.0, 1.0, 1.0};
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(terms[j].metric, "chatter.inputs." + info.input_names[j] + ".total_variation_rate");
    EXPECT_EQ(terms[j].weight, 1.0);
    EXPECT_EQ(terms[j].scale, scales[j]);
  }
  // Without limits at all, every scale is 1.
  PlantInfo bare;
  bare.input_names = {"u"};
  ASSERT_EQ(compose::default_objective(bare).size(), 1u);
  EXPECT_EQ(compose::default_objective(bare)[0].scale, 1.0);
}

TEST(ComposeTuneConfig, TheRealPlantsDefaultObjectiveHasATermPerInput) {
  const PlantInfo& info = base().plant.info;
  const std::vector<study::ObjectiveTerm> terms = compose::default_objective(info);
  ASSERT_EQ(terms.size(), info.input_names.size());
  for (std::size_t j = 0; j < terms.size(); ++j) {
    const double range = info.input_max.at(j) - info.input_min.at(j);
    EXPECT_EQ(terms[j].scale, std::isfinite(range) ? range : 1.0) << info.input_names[j];
  }
}

TEST(ComposeTuneConfig, TheValuesOfASmallTuneAreTheTexts) {
  const std::string text = with_tune(
      "[tune]\naggregate = \"mean+max\"\nmax_weight = 0.5\n"
      "constraints = [\"max_abs_error.h <= 20\"]\nsettled = false\nstarts = 2\n"
      "global_evaluations = 40\nlocal = \"none\"\ntolerance = 1e-4\nsensitivity = false\n"
      "[[tune.variables]]\nkey = \"reaching.rho\"\nmin = 0.0\nmax = 5.0\n"
      "[[tune.variables]]\nkey = \"smoothing.delta\"\nmin = 0.1\nmax = 1.0\nstart = 0.3\n"
      "[[tune.objective]]\nmetric = \"max_abs_error.h\"\nweight = 2.0\nscale = 50.0\n");
  const compose::TuneSetup s = compose::read_tune(parse(text), base());
  ASSERT_EQ(s.spec.variables.size(), 2u);
  // rho = 10 lies outside [0, 5]: no start, so the middle.
  EXPECT_FALSE(s.spec.variables[0].start.has_value());
  EXPECT_EQ(s.spec.variables[0].initial(), 2.5);
  ASSERT_TRUE(s.spec.variables[1].start.has_value());
  EXPECT_EQ(*s.spec.variables[1].start, 0.3);  // Its own start, not the configured 0.5.
  EXPECT_EQ(s.spec.aggregate, study::Aggregate::kMeanPlusMax);
  EXPECT_EQ(s.spec.max_weight, 0.5);
  ASSERT_EQ(s.spec.constraints.size(), 1u);
  EXPECT_EQ(s.spec.constraints[0].value, 20.0);
  EXPECT_EQ(s.constraints_origin, "[tune] constraints");
  EXPECT_FALSE(s.spec.settled);
  EXPECT_EQ(s.spec.optimizer.starts, 2);
  EXPECT_EQ(s.spec.optimizer.global_evaluations, 40);
  EXPECT_EQ(s.spec.optimizer.local, "none");
  EXPECT_EQ(s.spec.optimizer.tolerance, 1e-4);
  EXPECT_FALSE(s.spec.sensitivity);
  ASSERT_EQ(s.spec.objective.size(), 1u);
  EXPECT_EQ(s.spec.objective[0].metric, "max_abs_error.h");
  EXPECT_EQ(s.spec.objective[0].weight, 2.0);
  EXPECT_EQ(s.spec.objective[0].scale, 50.0);
  EXPECT_EQ(s.objective_origin, "[tune] objective");
  // Without scenarios: one, "nominal", without overrides.
  ASSERT_EQ(s.scenarios.size(), 1u);
  EXPECT_EQ(s.scenarios[0].name, "nominal");
  EXPECT_TRUE(s.scenarios[0].set.empty());
  EXPECT_EQ(s.scenarios[0].design, compose::StudyDesign::kNominal);
}

TEST(ComposeTuneConfig, ARedesignedScenarioKeepsThePlantParameter) {
  const std::string text =
      with_tune("[tune]\n" + kOneVariable +
                "[[tune.scenarios]]\nname = \"a\"\nset = { \"plant.params.dB_LO\" = -0.1 }\n"
                "[[tune.scenarios]]\nname = \"b\"\nredesign = true\n"
                "set = { \"plant.params.dB_LO\" = -0.2, \"reaching.rho\" = 3.0 }\n");
  const compose::TuneSetup s = compose::read_tune(parse(text), base());
  ASSERT_EQ(s.scenarios.size(), 2u);
  EXPECT_TRUE(s.scenarios[0].set.contains("plant.truth.dB_LO"));
  EXPECT_EQ(s.scenarios[1].design, compose::StudyDesign::kRedesigned);
  EXPECT_EQ(s.scenarios[1].set["plant.params.dB_LO"].value<double>(), -0.2);
  EXPECT_EQ(s.scenarios[1].set["reaching.rho"].value<double>(), 3.0);
  EXPECT_FALSE(s.scenarios[1].set.contains("plant.truth.dB_LO"));
}

TEST(ComposeTuneConfig, TheWorstCaseBoxIsTheTexts) {
  const std::string text = with_tune(
      "[tune]\n" + kOneVariable +
      "[tune.worst_case]\nbox = { \"plant.params.dB_LO\" = [-0.3, 0.0] }\nevaluations = 12\n"
      "rounds = 2\n");
  const compose::TuneSetup s = compose::read_tune(parse(text), base());
  ASSERT_EQ(s.worst_case.box.size(), 1u);
  EXPECT_EQ(s.worst_case.box[0].key, "plant.truth.dB_LO");
  EXPECT_EQ(s.worst_case.box[0].lower, -0.3);
  EXPECT_EQ(s.worst_case.box[0].upper, 0.0);
  EXPECT_EQ(s.worst_case.box[0].design, compose::StudyDesign::kNominal);
  EXPECT_EQ(s.worst_case.evaluations, 12);
  EXPECT_EQ(s.worst_case.rounds, 2);
  // Without the budgets, the documented defaults.
  const std::string plain = with_tune("[tune]\n" + kOneVariable +
                                      "[tune.worst_case]\nbox = { \"plant.params.dB_LO\" = [-0.3, "
                                      "0.0] }\n");
  const compose::TuneSetup d = compose::read_tune(parse(plain), base());
  EXPECT_EQ(d.worst_case.evaluations, 60);
  EXPECT_EQ(d.worst_case.rounds, 3);
}

TEST(ComposeTuneConfig, NoTuneIsRefusedNamingTheSource) {
  const std::string message = refusal(with_tune(""));
  EXPECT_TRUE(contains(message, "<test>")) << message;
  EXPECT_TRUE(contains(message, "[tune]")) << message;
  EXPECT_THROW((void)compose::read_tune(parse(with_tune("")), base()), ConfigError);
}

// Each bad [tune] refused at the value the text gives.
struct Bad {
  std::string tune;       // [tune] and what follows.
  std::string line_text;  // The line of the offending value...
  std::string value;      // ...and the value.
  std::string says;       // A word the message must have.
};

TEST(ComposeTuneConfig, EachBadKeyIsRefusedWhereItStands) {
  const std::vector<Bad> cases = {
      {"[tune]\nglobel = \"GN_ISRES\"\n" + kOneVariable, "globel", "\"GN_ISRES\"", "global"},
      {"[tune]\nglobal = \"GN_NOPE\"\n" + kOneVariable, "global =", "\"GN_NOPE\"", "GN_NOPE"},
      {"[tune]\nlocal = \"LN_NOPE\"\n" + kOneVariable, "local =", "\"LN_NOPE\"", "LN_NOPE"},
      {"[tune]\naggregate = \"median\"\n" + kOneVariable, "aggregate", "\"median\"", "mean"},
      {"[tune]\nmax_weight = -1.0\n" + kOneVariable, "max_weight", "-1.0", ">= 0"},
      {"[tune]\nglobal_evaluations = 2.5\n" + kOneVariable, "global_evaluations", "2.5", "whole"},
      {"[tune]\nnoise_realizations = 0\n" + kOneVariable, "noise_realizations", "0", "whole"},
      {"[tune]\nconstraints = [\"max_abs_error.hh <= 5\"]\n" + kOneVariable, "constraints",
       "[\"max", "max_abs_error.h"},
      {"[tune]\nscenarios = []\n" + kOneVariable, "scenarios", "[]", "empty"},
      {"[tune]\n[[tune.objective]]\nmetric = \"max_abs_error.hh\"\n" + kOneVariable, "metric",
       "\"max_abs_error.hh\"", "max_abs_error.h"},
      {"[tune]\n[[tune.variables]]\nkey = \"reaching.rho\"\nmin = 0.0\nmax = 20.0\nmnax = 1\n",
       "mnax", "1", "max"},
      {"[tune]\n" + kOneVariable + "[[tune.variables]]\nkey = \"reaching.rho\"  # again\n" +
           "min = 0.0\nmax = 1.0\n",
       "key = \"reaching.rho\"  # again", "\"reaching.rho\"", "twice"},
      {"[tune]\n" + kOneVariable +
           "[[tune.scenarios]]\nname = \"a\"\n[[tune.scenarios]]\nname = \"a\"  # again\n",
       "name = \"a\"  # again", "\"a\"", "a"},
      {"[tune]\n" + kOneVariable + "[[tune.scenarios]]\nname = \"a\"\nset = 1.0\n", "set =", "1.0",
       "table"},
      {"[tune]\n" + kOneVariable +
           "[tune.worst_case]\nbox = { \"plant.params.dB_LO\" = [0.0, "
           "-0.3] }\n",
       "box", "[0.0", "low < high"},
      {"[tune]\n" + kOneVariable + "[tune.worst_case]\nevaluations = 10\n", "[tune.worst_case]",
       "[tune.worst_case]", "box"},
  };
  for (const Bad& bad : cases) {
    const std::string text = with_tune(bad.tune);
    const std::string message = refusal(text);
    std::string at = test::toml_at(text, bad.line_text, bad.value);
    EXPECT_NE(at, "(not in the text)") << bad.tune;
    EXPECT_TRUE(located(message, at)) << "expected at " << at << ": " << message;
    EXPECT_TRUE(contains(message, bad.says)) << message;
    EXPECT_THROW((void)compose::read_tune(parse(text), base()), ConfigError) << bad.tune;
  }
}

TEST(ComposeTuneConfig, ABadBoundIsRefusedAtItsVariable) {
  for (const std::string bounds : {"min = 5.0\nmax = 1.0\n", "min = 0.0\nmax = 1.0\nlog = true\n",
                                   "min = 0.0\nmax = 1.0\nstart = 2.0\n"}) {
    const std::string text =
        with_tune("[tune]\n[[tune.variables]]\nkey = \"reaching.rho\"\n" + bounds);
    const std::string message = refusal(text);
    EXPECT_TRUE(contains(message, "tune.variables[0]")) << message;
    EXPECT_TRUE(contains(message, "reaching.rho")) << message;
    EXPECT_THROW((void)compose::read_tune(parse(text), base()), ConfigError) << bounds;
  }
  // No variable at all.
  const std::string none = with_tune("[tune]\nseed = 2\n");
  const std::string message = refusal(none);
  EXPECT_TRUE(contains(message, "tune.variables")) << message;
}

}  // namespace compose_tune_config_test
}  // namespace
}  // namespace smc
