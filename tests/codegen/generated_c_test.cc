// The generated C as C99 compilers, a static analyzer, the linker and the embedded target see
// it: no warnings under GCC's and Clang's strictest sets, nothing for clang --analyze, no symbol
// from outside libm's sqrt, fabs, pow and tanh, no global mutable state, and the test vectors
// that ship with it hold on the host.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <sstream>

#include "codegen_support.h"

namespace smc {
namespace {
namespace generated_c_test {

using codegen::Real;
using test::run_shell;
using test::sh;
namespace cs = test::codegen_support;

// Configurations that between them generate every controller kind, every law with memory,
// every libm function, a schedule, offsets and limits.
struct Case {
  std::string name, file;
  std::vector<std::string> sets, unsets;
};

std::vector<Case> cases() {
  const std::string aircraft = "aircraft_longitudinal";
  return {
      {"example2", cs::example(aircraft, "example2"), {}, {}},
      {"integral_action", cs::example(aircraft, "example2_integral"), {}, {}},
      {"fixed_gains", cs::example(aircraft, "example2_printed"), {}, {}},
      {"integral_sliding", cs::example("linear", "es_aircraft_ism"), {}, {}},
      {"scheduled", cs::example("maglev", "large_range_scheduled"), {}, {}},
      {"adaptive_gain", cs::example("linear", "adaptive_gain"), {}, {}},
      {"power_rate_tanh",
       cs::example(aircraft, "example2"),
       {"reaching.law=\"power_rate\"", "reaching.k=2", "reaching.alpha=0.5",
        "reaching.nonlinear_on=\"error\"", "smoothing.kind=\"tanh\"", "smoothing.delta=0.1"},
       {"reaching.lambda", "reaching.rho"}},
      {"super_twisting_saturation",
       cs::example(aircraft, "example2"),
       {"reaching.law=\"super_twisting\"", "reaching.k1=3", "reaching.k2=3",
        "reaching.nonlinear_on=\"error\"", "smoothing.kind=\"saturation\"", "smoothing.delta=0.1"},
       {"reaching.lambda", "reaching.rho"}},
  };
}

// Generated once per case and precision for the whole binary.
const cs::Generated& generated(const Case& c, Real real) {
  static std::map<std::string, cs::Generated> cache;
  const std::string key = c.name + "/" + codegen::to_string(real);
  auto it = cache.find(key);
  if (it == cache.end()) {
    it = cache.emplace(key, cs::generate(cs::job(c.file, c.sets, c.unsets), real)).first;
  }
  return it->second;
}

TEST(GeneratedC, CompilesWithoutAWarningUnderGccAndClang) {
  for (const Case& c : cases()) {
    for (const Real real : {Real::kDouble, Real::kFloat}) {
      const cs::Generated& g = generated(c, real);
      SCOPED_TRACE(c.name + " in " + codegen::to_string(real));
      const auto gcc = run_shell(
          "gcc -std=c99 -pedantic -Wall -Wextra -Wconversion -Wdouble-promotion -Wshadow "
          "-Wstrict-prototypes -Wmissing-prototypes -Werror -O2 -c " +
          sh(g.c_file()) + " -o " + sh(g.folder() / "gcc.o"));
      EXPECT_EQ(gcc.exit_code, 0) << gcc.err;
      // -Wpadded only says where the compiler pads the state struct: layout, not a defect.
      const auto clang = run_shell("clang -std=c99 -Weverything -Wno-padded -Werror -O2 -c " +
                                   sh(g.c_file()) + " -o " + sh(g.folder() / "clang.o"));
      EXPECT_EQ(clang.exit_code, 0) << clang.err;
      const auto analyze =
          run_shell("clang --analyze -std=c99 " + sh(g.c_file()) + " -o /dev/null");
      EXPECT_EQ(analyze.exit_code, 0) << analyze.err;
      EXPECT_EQ(analyze.out + analyze.err, "") << "clang --analyze reported";
    }
  }
}

// The object's symbols: undefined only libm's functions (in the precision's spelling), and
// nothing writable (no data or bss: no global mutable state, and so no heap bookkeeping).
TEST(GeneratedC, NeedsOnlyLibmAndHoldsNoGlobalState) {
  for (const Case& c : cases()) {
    for (const Real real : {Real::kDouble, Real::kFloat}) {
      const cs::Generated& g = generated(c, real);
      SCOPED_TRACE(c.name + " in " + codegen::to_string(real));
      const auto object = g.folder() / "nm.o";
      ASSERT_EQ(run_shell("gcc -std=c99 -O2 -c " + sh(g.c_file()) + " -o " + sh(object)).exit_code,
                0);
      const std::string f = real == Real::kFloat ? "f" : "";
      const std::set<std::string> allowed = {"sqrt" + f, "fabs" + f, "pow" + f, "tanh" + f};
      const auto undefined = run_shell("nm -u " + sh(object));
      ASSERT_EQ(undefined.exit_code, 0);
      std::istringstream lines(undefined.out);
      for (std::string type, name; lines >> type >> name;) {
        EXPECT_TRUE(allowed.count(name)) << "the generated code needs " << name;
      }
      const auto all = run_shell("nm " + sh(object));
      std::istringstream symbols(all.out);
      for (std::string line; std::getline(symbols, line);) {
        const std::regex writable("^[0-9a-f]+ [bBdDcCgGsS] (.*)$");
        std::smatch m;
        EXPECT_FALSE(std::regex_match(line, m, writable)) << "writable global: " << line;
      }
      const auto entry_points = run_shell("nm -g --defined-only " + sh(object));
      EXPECT_THAT(entry_points.out, ::testing::HasSubstr(" T smc_controller_step"));
      EXPECT_THAT(entry_points.out, ::testing::HasSubstr(" T smc_controller_init"));
    }
  }
}

// A harness that steps through PREFIX_test_vectors.h and prints the worst difference relative
// to each input's scale; its exit status says whether the file's own tolerance holds.
std::string vectors_harness(const cs::Generated& g) {
  std::string U = g.target.prefix;
  for (char& ch : U) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const std::string P = g.target.prefix;
  const std::string r = g.spec.p > 0 ? P + "_test_r[k]" : "NULL";
  return "#include <math.h>\n#include <stdio.h>\n#include \"" + P +
         "_test_vectors.h\"\nint main(void) {\n  " + P + "_state st;\n  " + P + "_real u[" + U +
         "_NUM_INPUTS];\n  double worst = 0.0;\n  int k, j;\n  " + P +
         "_init(&st);\n  for (k = 0; k < " + U + "_TEST_COUNT; ++k) {\n    if (" + P +
         "_step(&st, " + P + "_test_x[k], " + r + ", u) != 0) return 3;\n    for (j = 0; j < " + U +
         "_NUM_INPUTS; ++j) {\n      const double d = fabs((double)u[j] - (double)" + P +
         "_test_u[k][j]) / (double)" + P +
         "_test_u_scale[j];\n      if (!(d <= worst)) worst = d;\n    }\n  }\n  "
         "printf(\"%.3e\\n\", "
         "worst);\n  return worst <= " +
         U + "_TEST_TOLERANCE ? 0 : 1;\n}\n";
}

TEST(GeneratedC, ItsTestVectorsHoldOnTheHost) {
  for (const Case& c : cases()) {
    for (const Real real : {Real::kDouble, Real::kFloat}) {
      const cs::Generated& g = generated(c, real);
      SCOPED_TRACE(c.name + " in " + codegen::to_string(real));
      ASSERT_GT(g.spec.vectors.x.rows(), 100);
      const auto run = cs::build_and_run(g, "vectors", vectors_harness(g));
      ASSERT_NE(run.exit_code, -2) << run.err;
      EXPECT_EQ(run.exit_code, 0) << "worst relative difference " << run.out;
    }
  }
}

}  // namespace generated_c_test
}  // namespace
}  // namespace smc
