// The generated C of example 2 on the targets it is for: built for a Cortex-M4 with its
// single-precision FPU by Debian's arm-none-eabi-gcc (its size against the 2 KiB aim), and run
// under qemu-arm as an armhf Linux program on 10^5 random states and commands, against the
// same program built for x86-64: the same float commands to 2 ulp.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <climits>
#include <cstdint>
#include <cstdlib>
#include <sstream>

#include "codegen_support.h"

namespace smc {
namespace {
namespace embedded_target_test {

using codegen::Real;
using test::run_shell;
using test::sh;
namespace cs = test::codegen_support;

const cs::Generated& example2_float() {
  static const cs::Generated g =
      cs::generate(cs::job(cs::example("aircraft_longitudinal", "example2")), Real::kFloat);
  return g;
}

TEST(EmbeddedTarget, BuildsForACortexM4WithinTwoKilobytes) {
  if (!cs::have("arm-none-eabi-gcc")) {
    GTEST_SKIP() << "no arm-none-eabi-gcc: scripts/setup.sh installs gcc-arm-none-eabi";
  }
  const cs::Generated& g = example2_float();
  const auto object = g.folder() / "m4.o";
  const std::string flags =
      "-std=c99 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -Os -ffp-contract=off "
      "-pedantic -Wall -Wextra -Wconversion -Wdouble-promotion -Werror";
  const auto build =
      run_shell("arm-none-eabi-gcc " + flags + " -c " + sh(g.c_file()) + " -o " + sh(object));
  ASSERT_EQ(build.exit_code, 0) << build.err;
  // Section sizes: .text is the code, .rodata the gain tables.
  const auto size = run_shell("arm-none-eabi-size -A " + sh(object));
  ASSERT_EQ(size.exit_code, 0) << size.err;
  std::istringstream lines(size.out);
  long text = -1, rodata = 0, data = 0, bss = 0;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    std::string name;
    long bytes = 0;
    if (!(fields >> name >> bytes)) continue;
    if (name == ".text") text = bytes;
    if (name.rfind(".rodata", 0) == 0) rodata += bytes;
    if (name == ".data") data = bytes;
    if (name == ".bss") bss = bytes;
  }
  RecordProperty("text_bytes", static_cast<int>(text));
  RecordProperty("rodata_bytes", static_cast<int>(rodata));
  std::cout << "example 2 for Cortex-M4 (float, -Os): .text " << text << " B, .rodata " << rodata
            << " B\n";
  EXPECT_GT(text, 0);
  EXPECT_LE(text, 2048);
  EXPECT_EQ(data + bss, 0) << "the generated code has mutable globals";
  const auto undefined = run_shell("arm-none-eabi-nm -u " + sh(object));
  std::istringstream symbols(undefined.out);
  for (std::string type, name; symbols >> type >> name;) {
    EXPECT_TRUE(name == "sqrtf" || name == "fabsf" || name == "powf" || name == "tanhf")
        << "the Cortex-M4 object needs " << name;
  }
  // It links into a program with newlib's libm and nothing else of the generator's.
  const auto main_c = g.dir->write("m4_main.c",
                                   "#include \"smc_controller.h\"\nint main(void) {\n"
                                   "  static smc_controller_state st;\n"
                                   "  smc_controller_real x[8] = {0}, r[1] = {0}, u[2];\n"
                                   "  smc_controller_init(&st);\n"
                                   "  return smc_controller_step(&st, x, r, u);\n}\n");
  const auto link =
      run_shell("arm-none-eabi-gcc " + flags + " --specs=nosys.specs -I" + sh(g.folder()) + " " +
                sh(main_c) + " " + sh(g.c_file()) + " -lm -o " + sh(g.folder() / "m4.elf"));
  EXPECT_EQ(link.exit_code, 0) << link.err;
}

// A program that steps the controller through `count` random states and commands (a 32-bit
// xorshift, exact in float: every value is k 2^-23 times a float scale) and prints each command
// as the hex bits of its float.
std::string random_harness(const cs::Generated& g, int count) {
  std::string scales;
  for (Eigen::Index i = 0; i < g.spec.n; ++i) {
    const double peak = g.spec.vectors.x.col(i).cwiseAbs().maxCoeff();
    char b[32];
    std::snprintf(b, sizeof b, "%.9gf",
                  static_cast<double>(static_cast<float>(peak > 0 ? 2 * peak : 1)));
    scales += (i ? ", " : "") + std::string(b);
  }
  const double r_peak = g.spec.p > 0 ? g.spec.vectors.r.cwiseAbs().maxCoeff() : 1.0;
  char rs[32];
  std::snprintf(rs, sizeof rs, "%.9gf",
                static_cast<double>(static_cast<float>(r_peak > 0 ? 2 * r_peak : 1)));
  return "#include <stdio.h>\n#include <string.h>\n#include \"smc_controller.h\"\n"
         "static unsigned int state = 2463534242u;\n"
         "static float uniform(void) {\n  state ^= state << 13;\n  state ^= state >> 17;\n"
         "  state ^= state << 5;\n  return (float)((int)(state >> 8) - 8388608) / 8388608.0f;\n}\n"
         "int main(void) {\n  static const float scale[8] = {" +
         scales +
         "};\n  smc_controller_state st;\n  float x[8], r[1], u[2];\n  unsigned int bits;\n"
         "  int k, i;\n  smc_controller_init(&st);\n  for (k = 0; k < " +
         std::to_string(count) +
         "; ++k) {\n    for (i = 0; i < 8; ++i) x[i] = scale[i] * uniform();\n    r[0] = " +
         std::string(rs) +
         " * uniform();\n    smc_controller_step(&st, x, r, u);\n"
         "    for (i = 0; i < 2; ++i) {\n      memcpy(&bits, &u[i], sizeof bits);\n"
         "      printf(\"%08x\\n\", bits);\n    }\n  }\n  return 0;\n}\n";
}

// The distance in units in the last place of two floats given by their bits.
long long ulps(std::uint32_t a, std::uint32_t b) {
  const auto ordered = [](std::uint32_t v) -> long long {
    return (v & 0x80000000u) ? -static_cast<long long>(v & 0x7fffffffu) : static_cast<long long>(v);
  };
  return std::llabs(ordered(a) - ordered(b));
}

TEST(EmbeddedTarget, ArmhfUnderQemuGivesTheX86CommandsToTwoUlp) {
  if (!cs::have("arm-linux-gnueabihf-gcc") || !cs::have("qemu-arm")) {
    GTEST_SKIP() << "no arm-linux-gnueabihf-gcc or qemu-arm: scripts/setup.sh installs "
                    "crossbuild-essential-armhf and qemu-user";
  }
  const cs::Generated& g = example2_float();
  ASSERT_EQ(g.spec.n, 8);
  ASSERT_EQ(g.spec.m, 2);
  constexpr int kSamples = 100000;
  const auto harness = g.dir->write("random.c", random_harness(g, kSamples));
  const std::string common = "-std=c99 -O2 -ffp-contract=off -I" + sh(g.folder()) + " " +
                             sh(harness) + " " + sh(g.c_file()) + " -lm -o ";
  const auto host_exe = g.folder() / "random_x86", arm_exe = g.folder() / "random_armhf";
  const auto host = run_shell("gcc " + common + sh(host_exe));
  ASSERT_EQ(host.exit_code, 0) << host.err;
  const auto arm = run_shell("arm-linux-gnueabihf-gcc -static " + common + sh(arm_exe));
  ASSERT_EQ(arm.exit_code, 0) << arm.err;
  const auto a = run_shell(sh(host_exe));
  const auto b = run_shell("qemu-arm " + sh(arm_exe));
  ASSERT_EQ(a.exit_code, 0);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  std::istringstream ha(a.out), hb(b.out);
  long long worst = 0, count = 0, identical = 0;
  for (std::string sa, sb; ha >> sa && hb >> sb; ++count) {
    const long long d = ulps(static_cast<std::uint32_t>(std::stoul(sa, nullptr, 16)),
                             static_cast<std::uint32_t>(std::stoul(sb, nullptr, 16)));
    worst = std::max(worst, d);
    identical += d == 0 ? 1 : 0;
  }
  EXPECT_EQ(count, 2LL * kSamples);
  std::cout << "armhf (qemu-arm) against x86-64: " << identical << " of " << count
            << " commands bit for bit, worst " << worst << " ulp\n";
  EXPECT_LE(worst, 2);
}

}  // namespace embedded_target_test
}  // namespace
}  // namespace smc
