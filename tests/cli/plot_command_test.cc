// `smc plot`: a written run's figures redrawn in place, as SVG, in degrees, as chosen signals;
// two runs overlaid; every bad request refused with its reason.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <support/run_command.h>
#include <filesystem>
#include <fstream>

namespace smc {
namespace {
namespace plot_command_test {

namespace fs = std::filesystem;
using test::run_smc;
using test::sh;
using test::TempDir;
using ::testing::HasSubstr;

TEST(Plot, RedrawsOverlaysAndRefusesWhatItCannotDraw) {
  TempDir tmp;
  const fs::path ours = tmp.path() / "ours", printed = tmp.path() / "printed";
  ASSERT_EQ(run_smc("simulate --out " + sh(ours)).exit_code, 0);
  ASSERT_EQ(run_smc("simulate " + sh(fs::path(SMC_EXAMPLES_DIR) / "example2_printed.toml") +
                    " --out " + sh(printed))
                .exit_code,
            0);
  fs::remove(ours / "states.png");
  const auto redraw = run_smc("plot " + sh(ours) + " --degrees");
  ASSERT_EQ(redraw.exit_code, 0) << redraw.err;
  EXPECT_TRUE(fs::exists(ours / "states.png"));
  EXPECT_FALSE(fs::exists(ours / ".smc-plot"));  // No staging left behind.

  const auto svg = run_smc("plot " + sh(ours) + " --signals h,alpha --format svg");
  ASSERT_EQ(svg.exit_code, 0) << svg.err;
  EXPECT_THAT(svg.out, HasSubstr("signals.svg"));
  EXPECT_THAT(test::read_file(ours / "signals.svg"), HasSubstr("alpha"));

  const fs::path both = tmp.path() / "both";
  const auto overlay = run_smc("plot " + sh(ours) + " " + sh(printed) + " --out " + sh(both) +
                               " --labels 'our design,printed gains'");
  ASSERT_EQ(overlay.exit_code, 0) << overlay.err;
  for (const char* f : {"tracking.png", "states.png", "actual_inputs.png"}) {
    EXPECT_TRUE(fs::exists(both / f)) << f;
  }

  const auto needs_out = run_smc("plot " + sh(ours) + " " + sh(printed));
  EXPECT_EQ(needs_out.exit_code, 1);
  EXPECT_THAT(needs_out.err, HasSubstr("needs an output folder: give --out DIR"));
  const auto typo = run_smc("plot " + sh(ours) + " --signals alpah");
  EXPECT_EQ(typo.exit_code, 1);
  EXPECT_THAT(typo.err, HasSubstr("no signal 'alpah' in trajectory.csv (did you mean 'alpha'?)"));
  const auto format = run_smc("plot " + sh(ours) + " --format jpeg");
  EXPECT_EQ(format.exit_code, 1);
  EXPECT_THAT(format.err, HasSubstr("--format 'jpeg': give png, svg or pdf"));
  const auto not_a_run = run_smc("plot " + sh(tmp.path()));
  EXPECT_EQ(not_a_run.exit_code, 1);
  EXPECT_THAT(not_a_run.err, HasSubstr("is not a run folder of smc simulate --out"));
  // An overlay of runs with different columns (another plant) is refused.
  const fs::path pendulum = tmp.path() / "pendulum";
  ASSERT_EQ(run_smc("simulate " +
                    sh(fs::path(SMC_PLANTS_DIR) / "inverted_pendulum/examples/stabilize.toml") +
                    " --out " + sh(pendulum))
                .exit_code,
            0);
  const auto mixed =
      run_smc("plot " + sh(ours) + " " + sh(pendulum) + " --out " + sh(tmp.path() / "mixed"));
  EXPECT_EQ(mixed.exit_code, 1);
  EXPECT_THAT(mixed.err, HasSubstr("overlay runs of the same plant"));
  EXPECT_FALSE(fs::exists(tmp.path() / "mixed"));
}

}  // namespace plot_command_test
}  // namespace
}  // namespace smc
