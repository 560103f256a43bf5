// `smc codegen` as a user runs it: the files it writes and what it prints, --verify, the
// generated controller flown by `smc simulate --controller generated:DIR` (the same flight as the
// library's, digit for digit, in double), and every mistake refused by name with a non-zero exit
// and nothing written.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <support/run_command.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace smc {
namespace {
namespace codegen_command_test {

using test::run_smc;
using test::sh;
using ::testing::HasSubstr;

const std::string kExamples = SMC_EXAMPLES_DIR;

TEST(Codegen, WritesTheControllerItsVectorsAndAReadme) {
  const test::TempDir tmp;
  const auto out = tmp.path() / "gen";
  const auto r = run_smc("codegen --out " + sh(out) + " --prefix aircraft_smc --real float");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Generated aircraft_smc (float, 8 states, 2 inputs, 1 commands"));
  for (const char* file : {"aircraft_smc.h", "aircraft_smc.c", "aircraft_smc_test_vectors.h",
                           "README.md", "codegen.json"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(out / file)) << file;
  }
  const std::string header = test::read_file(out / "aircraft_smc.h");
  EXPECT_THAT(header, HasSubstr("typedef float aircraft_smc_real;"));
  EXPECT_THAT(header, HasSubstr("int aircraft_smc_step(aircraft_smc_state* st"));
  EXPECT_THAT(header, HasSubstr("gains fingerprint"));
  const std::string source = test::read_file(out / "aircraft_smc.c");
  EXPECT_THAT(source, HasSubstr("static const aircraft_smc_real"));
  EXPECT_EQ(source.find("malloc"), std::string::npos);
  EXPECT_EQ(source.find("printf"), std::string::npos);
  const nlohmann::json manifest = nlohmann::json::parse(test::read_file(out / "codegen.json"));
  EXPECT_EQ(manifest["prefix"], "aircraft_smc");
  EXPECT_EQ(manifest["real"], "float");
  // The elevator's limits (-25, +15 deg) are clamped to; the throttle has none.
  EXPECT_NEAR(manifest["u_max"][0].get<double>(), 15.0 * M_PI / 180.0, 1e-15);
  EXPECT_TRUE(manifest["u_max"][1].is_null());
}

TEST(Codegen, VerifyFliesItBackToBack) {
  const test::TempDir tmp;
  const auto r = run_smc("codegen --out " + sh(tmp.path() / "g") + " --verify");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Back to back over 15000 samples"));
  EXPECT_THAT(r.out, HasSubstr("dE_cmd: largest difference 0 = 0 of its peak"));
  EXPECT_THAT(r.out, HasSubstr("verified: within 1e-13 of each input's peak"));
}

// Unclamped, the generated step is the library's controller to the last bit: the flight on it
// gives the library flight's summary digit for digit.
TEST(Codegen, SimulateOnTheGeneratedControllerIsTheLibraryFlight) {
  const test::TempDir tmp;
  const auto gen = tmp.path() / "g";
  ASSERT_EQ(run_smc("codegen --out " + sh(gen) + " --no-clamp").exit_code, 0);
  const auto generated = run_smc("simulate --json --controller generated:" + sh(gen));
  ASSERT_EQ(generated.exit_code, 0) << generated.err;
  const auto library = run_smc("simulate --json");
  ASSERT_EQ(library.exit_code, 0) << library.err;
  nlohmann::json a = nlohmann::json::parse(generated.out), b = nlohmann::json::parse(library.out);
  EXPECT_THAT(a["controller"].dump(), HasSubstr("generated C"));
  EXPECT_EQ(a["metrics"], b["metrics"]);
  EXPECT_EQ(a["verdict"], b["verdict"]);
}

// Clamped at the elevator's deflection limits, example 3's slowed actuator no longer reaches
// its limit as fast: --verify says the clamp itself changes the verdict, and how to keep it.
TEST(Codegen, VerifySaysWhenClampingChangesTheVerdict) {
  const test::TempDir tmp;
  const auto r = run_smc("codegen " + sh(kExamples + "/example3_actuator.toml") + " --out " +
                         sh(tmp.path() / "g") + " --verify");
  EXPECT_THAT(r.out, HasSubstr("clamping the command at the input limits changes the design's"));
  EXPECT_THAT(r.out, HasSubstr("--no-clamp"));
  const auto kept = run_smc("codegen " + sh(kExamples + "/example3_actuator.toml") + " --out " +
                            sh(tmp.path() / "n") + " --no-clamp --verify");
  EXPECT_EQ(kept.exit_code, 0) << kept.out << kept.err;
  EXPECT_THAT(kept.out, HasSubstr("generated passed, library passed (the same)"));
}

TEST(Codegen, MistakesAreRefusedByNameAndWriteNothing) {
  const test::TempDir tmp;
  const auto out = tmp.path() / "g";
  const struct {
    std::string args, says;
  } bad[] = {
      {"--real half", "--real"},
      {"--prefix 9lives", "start it with a letter"},
      {"--prefix int", "C keyword"},
      {"--prefix 'a-b'", "only letters, digits and '_'"},
      {"--vectors 1000000", "not a number of samples in 0..100000"},
      {"--vectors -5", "--vectors -5 is not a number of samples"},
      {sh(kExamples + "/sampled_aircraft.toml"), "discretization = \"implicit\""},
      {"--set reaching.rhoo=3", "rhoo"},
  };
  for (const auto& b : bad) {
    const auto r = run_smc("codegen --out " + sh(out) + " " + b.args);
    EXPECT_NE(r.exit_code, 0) << b.args;
    EXPECT_THAT(r.err, HasSubstr(b.says)) << b.args;
    EXPECT_FALSE(std::filesystem::exists(out)) << b.args << " wrote " << out;
  }
  const auto no_out = run_smc("codegen");
  EXPECT_NE(no_out.exit_code, 0);
  EXPECT_THAT(no_out.err, HasSubstr("--out"));
  // A folder that is not empty needs --force.
  std::filesystem::create_directories(out);
  std::ofstream(out / "keep.txt") << "mine";
  const auto full = run_smc("codegen --out " + sh(out));
  EXPECT_NE(full.exit_code, 0);
  EXPECT_THAT(full.err, HasSubstr("--force"));
  EXPECT_TRUE(std::filesystem::exists(out / "keep.txt"));
}

TEST(Codegen, SimulateRefusesAFolderItCannotFly) {
  const test::TempDir tmp;
  const auto gen = tmp.path() / "g";
  ASSERT_EQ(run_smc("codegen --out " + sh(gen)).exit_code, 0);
  const struct {
    std::string args, says;
  } bad[] = {
      {"--controller generated:" + sh(tmp.path() / "none"), "no such folder"},
      {"--controller generated:" + sh(tmp.path()), "no codegen.json"},
      {"--controller bogus", "give generated:DIR"},
      // The folder holds the gains of rho = 10: this configuration's differ.
      {"--controller generated:" + sh(gen) + " --set reaching.rho=5", "regenerate it"},
  };
  for (const auto& b : bad) {
    const auto r = run_smc("simulate " + b.args);
    EXPECT_NE(r.exit_code, 0) << b.args;
    EXPECT_THAT(r.err, HasSubstr(b.says)) << b.args;
  }
  // A C file that does not compile: the compiler's words, and how to recover.
  std::ofstream(gen / "smc_controller.c", std::ios::app) << "\nthis is not C\n";
  const auto broken = run_smc("simulate --controller generated:" + sh(gen));
  EXPECT_NE(broken.exit_code, 0);
  EXPECT_THAT(broken.err, HasSubstr("did not compile"));
  EXPECT_THAT(broken.err, HasSubstr("regenerate it with smc codegen"));
}

}  // namespace codegen_command_test
}  // namespace
}  // namespace smc
