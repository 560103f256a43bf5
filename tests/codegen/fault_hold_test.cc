// What the generated step does with inputs it cannot use: a NaN or infinite state or command,
// or one so large the command overflows, holds the last command, leaves the memory as it was
// (a twin that never saw the fault steps on identically) and counts the fault; and every
// command it returns lies within the input limits, however far the state is driven.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "codegen_support.h"

namespace smc {
namespace {
namespace fault_hold_test {

using codegen::Real;
namespace cs = test::codegen_support;

// A C program that checks the contract and exits with the number of the first check that
// failed (0 when all hold), printing what it saw.
std::string harness(const cs::Generated& g) {
  const std::string P = g.target.prefix;
  std::string U = P;
  for (char& ch : U) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  // Under output feedback the step reads the measured outputs y instead of the states x.
  const bool of = g.spec.output_feedback();
  const Eigen::Index inputs = of ? g.spec.q : g.spec.n;
  const std::string n = std::to_string(inputs), m = std::to_string(g.spec.m);
  const std::string vx = of ? "_test_y" : "_test_x";
  const std::string r = g.spec.p > 0 ? "r" : "NULL";
  std::string limits;
  for (Eigen::Index j = 0; j < g.spec.m; ++j) {
    char b[160];
    std::snprintf(b, sizeof b,
                  "    if (u[%ld] > (%s)%.17g || u[%ld] < (%s)%.17g) return fail(9, \"limit\");\n",
                  static_cast<long>(j), (P + "_real").c_str(),
                  std::isfinite(g.spec.u_max(j)) ? g.spec.u_max(j) : 1e308, static_cast<long>(j),
                  (P + "_real").c_str(), std::isfinite(g.spec.u_min(j)) ? g.spec.u_min(j) : -1e308);
    limits += b;
  }
  const bool single = g.target.real == Real::kFloat;
  return "#include <float.h>\n#include <math.h>\n#include <stdio.h>\n#include <string.h>\n"
         "#include \"" +
         P +
         "_test_vectors.h\"\n"
         "static int fail(int code, const char* what) {\n  printf(\"%s\\n\", what);\n  return "
         "code;\n}\n"
         "int main(void) {\n  " +
         P + "_state a, b, saved;\n  " + P + "_real x[" + n + "], r[" +
         std::to_string(std::max<Eigen::Index>(g.spec.p, 1)) + "], u[" + m + "], held[" + m +
         "], ub[" + m + "];\n  int k, i, code;\n  " + P + "_init(&a);\n  " + P +
         "_init(&b);\n  for (k = 0; k < 20; ++k) {\n    " + P + "_step(&a, " + P + vx + "[k], " +
         (g.spec.p > 0 ? P + "_test_r[k]" : "NULL") + ", u);\n    " + P + "_step(&b, " + P + vx +
         "[k], " + (g.spec.p > 0 ? P + "_test_r[k]" : "NULL") +
         ", ub);\n  }\n  memcpy(held, u, sizeof u);\n  memcpy(&saved, &a, sizeof a);\n"
         "  /* 1: a NaN state. */\n  memcpy(x, " +
         P + vx + "[20], sizeof x);\n" +
         (g.spec.p > 0 ? "  memcpy(r, " + P + "_test_r[20], sizeof r);\n"
                       : std::string("  r[0] = 0;\n")) +
         "  x[0] = (" + P + "_real)NAN;\n  code = " + P + "_step(&a, x, " + r +
         ", u);\n"
         "  if (code != " +
         U +
         "_FAULT_INPUT) return fail(1, \"NaN state not refused\");\n"
         "  if (memcmp(u, held, sizeof u) != 0) return fail(2, \"NaN: command not held\");\n"
         "  /* 2: an infinite command (or state when there is none). */\n  memcpy(x, " +
         P + vx + "[20], sizeof x);\n" +
         (g.spec.p > 0 ? "  r[0] = (" + P + "_real)INFINITY;\n"
                       : "  x[" + std::to_string(inputs - 1) + "] = -(" + P + "_real)INFINITY;\n") +
         "  code = " + P + "_step(&a, x, " + r +
         ", u);\n"
         "  if (code != " +
         U +
         "_FAULT_INPUT) return fail(3, \"infinite input not refused\");\n"
         "  if (memcmp(u, held, sizeof u) != 0) return fail(4, \"inf: command not held\");\n"
         "  /* 3: finite inputs whose command overflows. */\n  for (i = 0; i < " +
         n + "; ++i) x[i] = (" + P + "_real)" + (single ? "FLT_MAX" : "DBL_MAX") + ";\n" +
         (g.spec.p > 0 ? "  memcpy(r, " + P + "_test_r[20], sizeof r);\n" : std::string()) +
         "  code = " + P + "_step(&a, x, " + r +
         ", u);\n"
         "  if (code == 0) {\n    /* The gains keep this command finite: the twin takes it too. "
         "*/\n"
         "    printf(\"overflow: finite\\n\");\n    " +
         P + "_step(&b, x, " + r +
         ", ub);\n"
         "    if (memcmp(u, ub, sizeof u) != 0) return fail(5, \"finite big input: twin "
         "differs\");\n"
         "    memcpy(&saved, &a, sizeof a);\n"
         "  } else {\n    printf(\"overflow: refused\\n\");\n"
         "    if (code != " +
         U +
         "_FAULT_OUTPUT) return fail(5, \"overflow: wrong code\");\n"
         "    if (memcmp(u, held, sizeof u) != 0) return fail(6, \"overflow: command not held\");\n"
         "    if (a.faults != 3) return fail(7, \"fault count\");\n  }\n"
         "  /* The memory is the one before the faults: the twin steps on identically. */\n"
         "  saved.fault = a.fault;\n  saved.faults = a.faults;\n"
         "  if (memcmp(&saved, &a, sizeof a) != 0) return fail(8, \"memory changed by a fault\");\n"
         "  for (k = 20; k < " +
         U + "_TEST_COUNT; ++k) {\n    " + P + "_step(&a, " + P + vx + "[k], " +
         (g.spec.p > 0 ? P + "_test_r[k]" : "NULL") + ", u);\n    " + P + "_step(&b, " + P + vx +
         "[k], " + (g.spec.p > 0 ? P + "_test_r[k]" : "NULL") +
         ", ub);\n    if (memcmp(u, ub, sizeof u) != 0) return fail(10, \"twin differs\");\n  }\n"
         "  /* Driven far, finite: every command within the limits. */\n  for (k = 1; k <= 30; "
         "++k) {\n"
         "    for (i = 0; i < " +
         n + "; ++i) x[i] = (" + P +
         "_real)((k % 2 ? 1 : -1) * pow(10.0, "
         "(double)(k % 10)) * (i + 1));\n"
         "    if (" +
         P + "_step(&a, x, " + r + ", u) != 0) continue;\n" + limits + "  }\n  return 0;\n}\n";
}

TEST(FaultHold, NonFiniteInputsHoldTheCommandAndLeaveTheMemory) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> configs = {
      {cs::example("aircraft_longitudinal", "example2"), {}},
      {cs::example("aircraft_longitudinal", "example2_integral"), {}},
      {cs::example("linear", "es_aircraft_ism"), {}},
      {cs::example("linear", "adaptive_gain"), {}},
      // The Kalman filter of the output-feedback example: a NaN reading, the observer's memory.
      {cs::example("aircraft_longitudinal", "output_feedback_aircraft"), {}},
  };
  for (const auto& [file, sets] : configs) {
    for (const Real real : {Real::kDouble, Real::kFloat}) {
      SCOPED_TRACE(file + " in " + codegen::to_string(real));
      const cs::Generated g = cs::generate(cs::job(file, sets), real);
      const auto run = cs::build_and_run(g, "faults", harness(g));
      ASSERT_NE(run.exit_code, -2) << run.err;
      EXPECT_EQ(run.exit_code, 0) << "check " << run.exit_code << " failed: " << run.out;
      // Example 2's gains overflow on a state of the largest finite numbers: that path is seen.
      if (file.find("example2.toml") != std::string::npos) {
        EXPECT_THAT(run.out, ::testing::HasSubstr("overflow: refused"));
      }
    }
  }
}

}  // namespace fault_hold_test
}  // namespace
}  // namespace smc
