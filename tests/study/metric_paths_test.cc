// Every metric by one dotted path: the paths a plant's run will have are known before it flies,
// each resolves to the metric it names, and a typo gets the nearest path.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/metric_paths.h>

namespace smc {
namespace {
namespace metric_paths_test {

using ::testing::HasSubstr;

Metrics sample() {
  Metrics m = metric_layout({"x1", "x2"}, {"u"}, 1, {"x1"});
  m.duration = 5.0;
  m.tracking[0].max_abs = 0.25;
  m.states[1].iae = 1.5;
  m.tracking[0].final = -0.125;
  m.states[1].max_rate_final = 0.5;
  m.inputs[0].total_variation_rate = 7.0;
  m.sliding[0].sign_switch_rate = 3.0;
  m.reaching_time = 0.75;
  m.inputs[0].total_variation_rate_run = 9.0;
  m.inputs[0].high_frequency_fraction_run = 0.375;
  m.sliding[0].sign_switch_rate_run = 2.5;
  m.tracking[0].overshoot = 0.0625;
  m.chatter_window_start = 0.75;
  m.switch_band = 1e-9;
  return m;
}

TEST(MetricPaths, EachPathNamesItsMetric) {
  const Metrics m = sample();
  EXPECT_EQ(metric_value(m, "duration"), 5.0);
  EXPECT_EQ(metric_value(m, "max_abs_error.x1"), 0.25);
  EXPECT_EQ(metric_value(m, "tracking.x1.max_abs"), 0.25);
  EXPECT_EQ(metric_value(m, "state_deviation.x2.iae"), 1.5);
  EXPECT_EQ(metric_value(m, "chatter.inputs.u.total_variation_rate"), 7.0);
  EXPECT_EQ(metric_value(m, "metrics.chatter.sliding.s1.sign_switch_rate"), 3.0);
  EXPECT_EQ(metric_value(m, "reaching_time"), 0.75);
  EXPECT_EQ(metric_value(m, "tracking.x1.final"), -0.125);
  EXPECT_EQ(metric_value(m, "state_deviation.x2.max_rate_final"), 0.5);
  EXPECT_EQ(metric_value(m, "chatter.inputs.u.total_variation_rate_run"), 9.0);
  EXPECT_EQ(metric_value(m, "chatter.inputs.u.high_frequency_fraction_run"), 0.375);
  EXPECT_EQ(metric_value(m, "chatter.sliding.s1.sign_switch_rate_run"), 2.5);
  EXPECT_EQ(metric_value(m, "chatter.window_start"), 0.75);
  EXPECT_EQ(metric_value(m, "chatter.switch_band"), 1e-9);
  EXPECT_EQ(metric_value(m, "tracking.x1.overshoot"), 0.0625);
  Metrics never = m;
  never.reaching_time.reset();
  EXPECT_FALSE(metric_value(never, "reaching_time").has_value());
  // Undefined: no settling time in this sample.
  EXPECT_FALSE(metric_value(m, "tracking.x1.settling_time").has_value());
}

TEST(MetricPaths, TheLayoutListsThePathsOfARun) {
  const std::vector<std::string> paths = metric_paths(sample());
  EXPECT_EQ(paths, metric_paths(metric_layout({"x1", "x2"}, {"u"}, 1, {"x1"})));
  // duration, max_abs_error, 9 per tracked output (7 + overshoot, settling_time), 7 per state,
  // final_window_start, reaching time and ε, saturation, 2 of effort, the cutoff, the chatter
  // window's start and the switch band, 4 of chatter per input and 3 per s_i.
  EXPECT_EQ(paths.size(), 1u + 1u + 9u + 2u * 7u + 1u + 2u + 1u + 2u + 3u + 4u + 3u);
  for (const std::string& p : paths) EXPECT_NO_THROW((void)metric_value(sample(), p)) << p;
}

TEST(MetricPaths, ATypoGetsTheNearestPath) {
  try {
    (void)metric_value(sample(), "chatter.inputs.u.total_variaton_rate");
    FAIL() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'chatter.inputs.u.total_variation_rate'?"));
  }
}

// metric_values() reads several paths in one pass: each as metric_value() reads it alone, in
// the order given (a path twice, both), and the first unknown path refused as metric_value()
// refuses it.
TEST(MetricPaths, SeveralPathsInOnePassAreEachAsReadAlone) {
  Metrics m = sample();
  m.reaching_time.reset();
  std::vector<std::string> paths = metric_paths(m);
  paths.push_back("metrics.max_abs_error.x1");
  paths.push_back("duration");
  const std::vector<std::optional<double>> values = metric_values(m, paths);
  ASSERT_EQ(values.size(), paths.size());
  for (std::size_t i = 0; i < paths.size(); ++i) {
    EXPECT_EQ(values[i], metric_value(m, paths[i])) << paths[i];
  }
  EXPECT_TRUE(metric_values(m, {}).empty());
  try {
    (void)metric_values(m, {"duration", "chatter.inputs.u.total_variaton_rate", "nothing"});
    FAIL() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'chatter.inputs.u.total_variation_rate'?"));
  }
}

}  // namespace metric_paths_test
}  // namespace
}  // namespace smc
