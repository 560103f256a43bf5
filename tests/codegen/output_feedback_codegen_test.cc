// smc codegen on output feedback (framework/codegen, framework/compose/src/codegen_job.cc): the
// output-feedback example, plants/aircraft_longitudinal/examples/output_feedback_aircraft.toml,
// generated with its Kalman filter or a Luenberger observer, at the control rate and with a
// sensor five control periods apart, and flown back to back with the library's estimator and
// controller: the same commands to the last bit in double, within 1e-5 of their peaks in float;
// the test vectors hold the readings y; and the estimators without a generator refuse by name.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/codegen/generate.h>
#include <smc/compose/codegen_job.h>
#include <smc/compose/config.h>
#include <smc/compose/simulate_config.h>
#include <support/real_plugins.h>
#include <support/run_command.h>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace smc {
namespace {
namespace output_feedback_codegen_test {

using ::testing::HasSubstr;

const std::filesystem::path kExample = std::filesystem::path(SMC_PLANTS_DIR) /
                                       "aircraft_longitudinal" / "examples" /
                                       "output_feedback_aircraft.toml";

// The example with `sets` applied after `unsets` removed, 5 s of it (5000 control samples).
compose::SimulationJob job(const std::vector<std::string>& unsets = {},
                           const std::vector<std::string>& sets = {}) {
  compose::Config config = compose::Config::from_file(kExample);
  for (const std::string& key : unsets) config.remove_key(key);
  for (const std::string& assignment : sets) config.apply_override(assignment);
  config.apply_override("simulation.t_final=5.0");
  return compose::prepare_simulation(config, test::real_plugins());
}

const std::vector<std::string> kLuenberger = {
    "estimator.kind=\"luenberger\"",
    "estimator.poles=[-8.0, -9.0, -10.0, -12.0, -14.0, -16.0, "
    "-18.0, -20.0]"};

// The job's controller generated into `dir`; its spec.
codegen::ControllerSpec generate_into(const compose::SimulationJob& j,
                                      const std::filesystem::path& dir, codegen::Real real) {
  const codegen::ControllerSpec spec = compose::codegen_spec(j, "output_feedback_aircraft.toml");
  codegen::Target target;
  target.real = real;
  std::filesystem::create_directories(dir);
  for (const codegen::GeneratedFile& file : codegen::generate(spec, target)) {
    std::ofstream(dir / file.name) << file.text;
  }
  return spec;
}

std::string read(const std::filesystem::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The generated step in the loop against the library's estimator and controller beside it.
void expect_back_to_back(const compose::SimulationJob& j, codegen::Real real, double tolerance) {
  const test::TempDir tmp;
  generate_into(j, tmp.path() / "c", real);
  const compose::BackToBackRun run = compose::back_to_back(j, tmp.path() / "c");
  ASSERT_EQ(run.report.samples, 5000);
  EXPECT_EQ(run.report.faults, 0);
  ASSERT_EQ(run.report.max_abs.size(), 2);
  for (Eigen::Index i = 0; i < 2; ++i) {
    EXPECT_GT(run.report.peak(i), 0.1) << "input " << i;  // The commands do move.
    EXPECT_LE(run.report.max_abs(i), tolerance * run.report.peak(i)) << "input " << i;
  }
  EXPECT_TRUE(run.same_verdict());
  EXPECT_TRUE(run.generated.completed()) << run.generated.message;
}

TEST(OutputFeedbackCodegen, TheKalmanFilterInDoubleIsTheLibrarysToTheLastBit) {
  expect_back_to_back(job(), codegen::Real::kDouble, 0.0);
}

TEST(OutputFeedbackCodegen, ALuenbergerObserverReadEveryFifthSampleIsTheLibrarys) {
  std::vector<std::string> sets = kLuenberger;
  sets.push_back("measurement.period=0.005");
  expect_back_to_back(job({"estimator"}, sets), codegen::Real::kDouble, 0.0);
}

TEST(OutputFeedbackCodegen, InFloatTheCommandsAreWithinTheFloatTolerance) {
  expect_back_to_back(job(), codegen::Real::kFloat, 1e-5);
  expect_back_to_back(job({"estimator"}, kLuenberger), codegen::Real::kFloat, 1e-5);
}

TEST(OutputFeedbackCodegen, TheStepTakesTheMeasuredOutputsAndTheVectorsHoldThem) {
  const test::TempDir tmp;
  const codegen::ControllerSpec spec =
      generate_into(job({}, {"measurement.period=0.002"}), tmp.path(), codegen::Real::kDouble);
  EXPECT_EQ(spec.q, 4);
  EXPECT_EQ(spec.output_names, (std::vector<std::string>{"u", "q", "theta", "h"}));
  EXPECT_EQ(spec.estimator.kind, "linear_observer");
  EXPECT_EQ(spec.estimator.scalar("sensor_every"), 2.0);
  EXPECT_EQ(spec.vectors.y.rows(), 256);
  EXPECT_EQ(spec.vectors.y.cols(), 4);
  EXPECT_EQ(spec.vectors.x.size(), 0);
  const std::string h = read(tmp.path() / "smc_controller.h");
  EXPECT_THAT(h, HasSubstr("#define SMC_CONTROLLER_NUM_MEASURED 4 /* y, the measured outputs: "
                           "u, q, theta, h */"));
  EXPECT_THAT(h, HasSubstr("#define SMC_CONTROLLER_SENSOR_EVERY 2"));
  EXPECT_THAT(h, HasSubstr("const smc_controller_real y[], const smc_controller_real r[]"));
  EXPECT_THAT(read(tmp.path() / "smc_controller_test_vectors.h"),
              HasSubstr("smc_controller_test_y[256][4]"));
  const codegen::GeneratedFolder folder = codegen::read_folder(tmp.path());
  EXPECT_EQ(folder.q, 4);
  EXPECT_EQ(folder.n, 8);
}

TEST(OutputFeedbackCodegen, AFolderOfOutputFeedbackIsRefusedInAFullStateLoop) {
  const test::TempDir tmp;
  generate_into(job(), tmp.path(), codegen::Real::kDouble);
  try {
    compose::compile_for(job({"estimator", "measurement"}), tmp.path());
    FAIL() << "a full-state job took a folder of output feedback";
  } catch (const CodegenError& e) {
    EXPECT_EQ(e.kind(), CodegenError::Kind::kBadDirectory);
    EXPECT_THAT(e.what(), HasSubstr("generated for 4 measured outputs"));
  }
}

TEST(OutputFeedbackCodegen, TheSlidingModeObserversAndTheDifferentiatorRefuseByName) {
  const std::vector<std::string> all_states = {
      "measurement.outputs=[\"u\", \"q\", \"theta\", \"h\", \"dE\", \"dTH\", \"dTH_dot\"]",
      "measurement.noise_std=[0.1, 0.0005, 0.0005, 0.5, 0.0005, 0.001, 0.001]"};
  const auto refused = [](const compose::SimulationJob& j, const std::string& name) {
    try {
      compose::codegen_spec(j, "output_feedback_aircraft.toml");
      ADD_FAILURE() << name << " was generated";
    } catch (const CodegenError& e) {
      EXPECT_EQ(e.kind(), CodegenError::Kind::kNotGenerated) << name;
      EXPECT_THAT(e.what(), HasSubstr("the " + name +
                                      " estimator is not generated yet: generate luenberger "
                                      "or kalman"));
    }
  };
  for (const char* kind : {"sliding_mode", "walcott_zak"}) {
    std::vector<std::string> sets = all_states;
    sets.push_back(std::string("estimator.kind=\"") + kind + "\"");
    sets.push_back("estimator.output_poles=-20.0");
    sets.push_back("estimator.sliding_poles=[-10.0]");
    sets.push_back("estimator.rho=1.0");
    refused(job({"estimator", "measurement.outputs", "measurement.noise_std"}, sets), kind);
  }
  refused(job({"estimator"}, {"estimator.kind=\"differentiator\"", "estimator.L=100.0"}),
          "differentiator");
}

}  // namespace output_feedback_codegen_test
}  // namespace
}  // namespace smc
