// The comparison grid: every row of the shipped aircraft grid flies to the last bit as the same
// overrides flown alone, the pole-placement variant is the LQR sliding poles moved 30% faster,
// the answer does not depend on the thread count, failures are rows, and a bad grid is refused
// by name.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/core/metric_paths.h>
#include <algorithm>
#include <complex>
#include <fstream>

#include <smc/compose/compare_run.h>
#include <smc/compose/design_config.h>
#include <smc/compose/simulate_config.h>
#include <smc/output/gnuplot.h>
#include <smc/report/compare_files.h>
#include <smc/report/compare_report.h>

#include "support/example2.h"
#include "support/real_plugins.h"
#include "support/run_command.h"
#include "support/sanitized.h"

namespace smc {
namespace {
namespace compare_test {

using ::testing::HasSubstr;

const std::string kGrid =
    std::string(SMC_PROJECT_DIR) + "/plants/aircraft_longitudinal/examples/compare_aircraft.toml";

// The shipped grid at a 4 ms step with small tuning budgets, and under the sanitizers 5 s
// flights: the same rows and questions at a fraction of the cost.
const std::vector<std::string> kCheaper = [] {
  std::vector<std::string> sets = {"simulation.dt=0.004", "tune.global_evaluations=4",
                                   "tune.local_evaluations=2"};
  if (test::kSanitized) sets.push_back("simulation.t_final=5");
  return sets;
}();

std::vector<std::pair<std::vector<std::string>, std::optional<double>>> metric_list(
    const Metrics& m) {
  std::vector<std::pair<std::vector<std::string>, std::optional<double>>> out;
  visit_metrics(m, [&](const std::vector<std::string>& path, std::optional<double> v) {
    out.emplace_back(path, v);
  });
  return out;
}

TEST(Compare, EveryRowOfTheShippedGridFliesAsItsOverridesFlownAlone) {
  const compose::Config grid = compose::load_config(kGrid, kCheaper);
  const compose::CompareJob job = compose::prepare_compare(grid, test::real_plugins());
  ASSERT_EQ(job.variants.size(), 2u * 8u * 2u);
  ASSERT_EQ(job.setup.scenarios.size(), 3u);
  const study::CompareResult r = compose::run_compare(job);
  ASSERT_EQ(r.rows.size(), job.variants.size() * 3);
  std::size_t flown = 0;
  for (const study::CompareRow& row : r.rows) {
    SCOPED_TRACE(job.variants[row.variant].name + " on " + job.setup.scenarios[row.scenario].name);
    ASSERT_TRUE(row.failure.empty()) << row.failure;
    // What `smc simulate GRID --unset ... --set ...` reads: the row's own words, as text.
    std::vector<std::string> sets = kCheaper;
    sets.insert(sets.end(), row.set.begin(), row.set.end());
    const compose::SimulationJob alone = compose::prepare_simulation(
        compose::load_config(kGrid, sets, row.unset), test::real_plugins());
    const SimulationResult result = compose::run_simulation(alone);
    EXPECT_EQ(result.outcome, row.result.outcome);
    EXPECT_EQ(result.t_end, row.result.t_end);
    EXPECT_EQ(metric_list(result.metrics), metric_list(row.result.metrics));
    EXPECT_EQ(compose::judge(alone, result).passed(), row.verdict->passed());
    ++flown;
  }
  EXPECT_EQ(flown, r.rows.size());
  // Each tuned variant carries its tuned gains in its rows' overrides.
  for (std::size_t v = 0; v < job.variants.size(); ++v) {
    if (!job.variants[v].tuned) continue;
    ASSERT_TRUE(r.tunings[v].failure.empty()) << r.tunings[v].failure;
    ASSERT_FALSE(r.tunings[v].values.empty());
    const std::string key = r.tunings[v].values.front().first + "=";
    const std::vector<std::string>& set = r.rows[v * 3].set;
    EXPECT_TRUE(std::any_of(set.begin(), set.end(), [&](const std::string& s) {
      return s.rfind(key, 0) == 0;
    })) << job.variants[v].name;
  }
}

TEST(Compare, ThePolePlacementVariantIsTheLqrSlidingPolesThirtyPercentFaster) {
  const compose::Config grid = compose::load_config(kGrid, {});
  const compose::CompareJob job = compose::prepare_compare(grid, test::real_plugins());
  // Design the base (LQR) and the placed surface, and compare their sliding poles.
  const auto poles = [&](std::size_t surface) {
    std::vector<std::size_t> choice(job.setup.axes.size(), 0);
    choice[0] = surface;
    const compose::DesignJob d =
        compose::run_design(compose::cell_config(grid, job.setup, choice, 0), test::real_plugins());
    std::vector<std::complex<double>> p(
        d.design.surface.sliding_poles.data(),
        d.design.surface.sliding_poles.data() + d.design.surface.sliding_poles.size());
    std::sort(p.begin(), p.end(), [](auto a, auto b) {
      return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
    });
    return p;
  };
  ASSERT_EQ(job.setup.axes[0].name, "surface");
  ASSERT_EQ(job.setup.axes[0].choices[1].name, "place_lqr_x1.3");
  const auto lqr = poles(0), placed = poles(1);
  ASSERT_EQ(lqr.size(), 6u);
  ASSERT_EQ(placed.size(), 6u);
  for (std::size_t i = 0; i < lqr.size(); ++i) {
    // The file gives them to 7 digits.
    EXPECT_LT(std::abs(placed[i] - 1.3 * lqr[i]), 1e-6 * std::abs(lqr[i])) << i;
  }
}

// A small grid on the aircraft: two laws, two scenarios, 4 ms step.
std::string small_grid(const std::string& axes) {
  return test::example2_at_4ms(R"(["max_abs_error.h <= 50"])") + axes;
}

compose::Config config_of(const std::string& text) {
  return compose::Config::from_string(text, "grid.toml", ".");
}

const char* kTwoLaws = R"(
[compare]
[[compare.reaching]]
name = "paper"
[[compare.reaching]]
name = "exponential"
unset = ["reaching"]
set = { reaching = { law = "exponential", k = 5.0, q = 3.0 } }
[[compare.scenario]]
name = "nominal"
[[compare.scenario]]
name = "dB25"
set = { "plant.params.dB_LO" = -0.25 }
)";

TEST(Compare, TheAnswerIsTheSameForAnyThreadCount) {
  const compose::Config grid = config_of(small_grid(kTwoLaws));
  const nlohmann::json one = report::compare_json(
      compose::prepare_compare(grid, test::real_plugins(), 1),
      compose::run_compare(compose::prepare_compare(grid, test::real_plugins(), 1)));
  const compose::CompareJob job = compose::prepare_compare(grid, test::real_plugins(), 2);
  const nlohmann::json two = report::compare_json(job, compose::run_compare(job));
  EXPECT_EQ(one.dump(), two.dump());
  EXPECT_EQ(one["rows"].size(), 4u);
  // Ranked by the first column, the altitude's IAE, on the worst scenario.
  EXPECT_EQ(one["rank_by"], "tracking.h.iae");
}

// The figures of a comparison: the ranking metric with its unit from the plant, the best
// variant at the top of the bar chart as in the table, and each heat-map value in the colour
// that reads on its cell.
TEST(CompareFigures, UnitsRankOrderAndTextColours) {
  const compose::CompareJob job =
      compose::prepare_compare(config_of(small_grid(kTwoLaws)), test::real_plugins());
  const study::CompareResult r = compose::run_compare(job);
  test::TempDir dir;
  const output::FigureSet f = report::compare_figure_scripts(dir.path(), job, r);
  ASSERT_EQ(f.scripts.size(), 2u);
  const std::string& ranking = f.scripts[0].second;
  const std::string& heat = f.scripts[1].second;
  // h is in ft: its IAE in ft·s.
  EXPECT_THAT(ranking, HasSubstr(output::gnuplot_string("tracking.h.iae [ft·s] (worst scenario)")));
  EXPECT_THAT(heat, HasSubstr("set cblabel " + output::gnuplot_string("tracking.h.iae [ft·s]")));
  // Rank 0 (the best) at the top: an explicit range written top to bottom, from high to low.
  EXPECT_THAT(ranking, HasSubstr("set yrange [2-0.4:-0.6]"));
  EXPECT_THAT(
      ranking,
      HasSubstr(output::gnuplot_string(job.variants[r.ranking[0].variant].name, 80) + " 0"));
  EXPECT_THAT(heat, HasSubstr("set yrange [2-0.5:-0.5]"));
  // The cells: the largest value sits on the darkest colour (#800026), the smallest on the
  // lightest (#ffffcc); the text is white on the one and black on the other.
  std::ifstream csv(dir.path() / ".heatmap.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "scenario,variant,value,text");
  double low = 1e300, high = -1e300;
  long low_text = -1, high_text = -1;
  while (std::getline(csv, line)) {
    const std::size_t c3 = line.rfind(',');
    const std::size_t c2 = line.rfind(',', c3 - 1);
    const double v = std::stod(line.substr(c2 + 1, c3 - c2 - 1));
    const long text = std::stol(line.substr(c3 + 1));
    if (v < low) low = v, low_text = text;
    if (v > high) high = v, high_text = text;
  }
  ASSERT_LT(low, high);
  EXPECT_EQ(low_text, 0x000000);
  EXPECT_EQ(high_text, 0xFFFFFF);
  EXPECT_THAT(heat, HasSubstr("tc rgb variable"));
  EXPECT_EQ(f.data, (std::vector<std::string>{".ranking.csv", ".heatmap.csv"}));
}

// A unit step on the double integrator under two laws: the default columns describe the
// response, and none is the step's initial error, which every row shares.
TEST(Compare, TheDefaultColumnsDescribeTheResponseNotTheStep) {
  const std::string text = R"(
[plant]
plugin = "linear"
[plant.params]
A = [[0.0, 1.0], [0.0, 0.0]]
B = [[0.0], [1.0]]
[surface]
designer = "lqr"
[reaching]
law = "unit_vector"
lambda = [-2.0]
rho = 1.0
[smoothing]
kind = "unit_vector_delta"
delta = 0.05
[reference]
output = "x1"
kind = "step"
value = 1.0
[simulation]
dt = 0.001
t_final = 8.0
[compare]
[[compare.reaching]]
name = "slow"
[[compare.reaching]]
name = "fast"
set = { "reaching.rho" = 4.0, "reaching.lambda" = [-6.0] }
)";
  const compose::CompareJob job = compose::prepare_compare(
      compose::Config::from_string(text, "grid.toml", std::string(SMC_PROJECT_DIR) + "/plants"),
      test::real_plugins());
  const std::vector<std::string> expected = {"tracking.x1.iae",
                                             "tracking.x1.max_abs_final",
                                             "tracking.x1.overshoot",
                                             "tracking.x1.settling_time",
                                             "chatter.inputs.u1.total_variation_rate",
                                             "chatter.inputs.u1.high_frequency_fraction",
                                             "reaching_time",
                                             "saturation_fraction.u1",
                                             "effort.u1.rms"};
  EXPECT_EQ(job.setup.metrics, expected);
  EXPECT_EQ(job.setup.rank_by, "tracking.x1.iae");
  const study::CompareResult r = compose::run_compare(job);
  ASSERT_EQ(r.rows.size(), 2u);
  // What was dropped: max |e| is the step itself, 1 in every row.
  for (const study::CompareRow& row : r.rows) {
    ASSERT_TRUE(row.result.completed());
    EXPECT_EQ(*metric_value(row.result.metrics, "max_abs_error.x1"), 1.0);
  }
  // The response columns tell the two laws apart.
  for (const char* path : {"tracking.x1.iae", "tracking.x1.settling_time"}) {
    EXPECT_NE(*metric_value(r.rows[0].result.metrics, path),
              *metric_value(r.rows[1].result.metrics, path))
        << path;
  }
  const std::string table = report::compare_markdown(job, r);
  EXPECT_THAT(table, HasSubstr("| IAE x1 | final abs e x1 | overshoot x1 | t settle x1 | TV u1 |"));
}

TEST(Compare, AVariantThatDoesNotDesignOrDivergesIsARowWithItsReason) {
  const compose::Config grid = config_of(small_grid(R"(
[compare]
[[compare.surface]]
name = "lqr"
# Six equal sliding poles: more than rank A12 = 2 allows, so the surface cannot be placed.
[[compare.surface]]
name = "impossible"
unset = ["surface"]
set = { surface = { designer = "pole_placement", poles = [-2.0, -2.0, -2.0, -2.0, -2.0, -2.0] } }
[[compare.scenario]]
name = "nominal"
# Any state beyond 10 (h climbs to 200 ft) counts as divergence: this scenario does not fly.
[[compare.scenario]]
name = "tight"
set = { "simulation.divergence_limit" = 10.0 }
)"));
  const compose::CompareJob job = compose::prepare_compare(grid, test::real_plugins());
  const study::CompareResult r = compose::run_compare(job);
  ASSERT_EQ(r.rows.size(), 4u);
  EXPECT_TRUE(r.rows[0].failure.empty()) << r.rows[0].failure;
  EXPECT_TRUE(r.rows[0].stable());
  EXPECT_TRUE(r.rows[1].failure.empty()) << r.rows[1].failure;
  EXPECT_EQ(r.rows[1].result.outcome, Outcome::kDiverged);
  EXPECT_LT(r.rows[1].result.t_end, 15.0);
  EXPECT_FALSE(r.rows[1].stable());
  for (std::size_t i : {2u, 3u}) {
    EXPECT_THAT(r.rows[i].failure, HasSubstr("poles")) << i;
    EXPECT_FALSE(r.rows[i].stable());
  }
  // Neither variant flies everywhere: both have no value; the grid order stays.
  EXPECT_FALSE(r.ranking.front().worst.has_value());
  EXPECT_EQ(r.ranking.front().variant, 0u);
  const std::string table = report::compare_markdown(job, r);
  EXPECT_THAT(table, HasSubstr("failed: "));
  EXPECT_THAT(table, HasSubstr("diverged at "));
}

// x' = a x + u, u = L x: two gains on a stable and an unstable plant, settled required; with
// `bound`, a bound on the IAE too.
std::string gains_grid(const std::string& bound) {
  return R"(
[plant]
plugin = "linear"
[plant.params]
A = [[-1.0]]
B = [[1.0]]
[controller]
kind = "fixed"
L = [[-1.0]]
M = [[1.0]]
N = [[0.0]]
rho = 0.0
delta = 1.0
[simulation]
t_final = 8.0
dt = 0.01
[simulation.initial_state]
x1 = 1.0
[requirements]
settled = true
)" + bound +
         R"(
[compare]
rank_by = "state_deviation.x1.iae"
metrics = ["state_deviation.x1.iae"]
[[compare.gain]]
name = "soft"
[[compare.gain]]
name = "firm"
set = { "controller.L" = [[-3.0]] }
[[compare.scenario]]
name = "nominal"
[[compare.scenario]]
name = "unstable"
set = { "plant.params.A" = [[2.0]] }
)";
}

TEST(CompareReport, PassedIsOneColumnWithStableWhenNoBoundIsRequired) {
  const compose::CompareJob job =
      compose::prepare_compare(config_of(gains_grid("")), test::real_plugins());
  const study::CompareResult r = compose::run_compare(job);
  ASSERT_EQ(r.rows.size(), 4u);
  // They coincide row by row, by definition: and the grid has both answers.
  std::size_t stable = 0;
  for (const study::CompareRow& row : r.rows) {
    ASSERT_TRUE(row.verdict.has_value());
    EXPECT_EQ(row.stable(), row.verdict->passed());
    stable += row.stable() ? 1 : 0;
  }
  ASSERT_EQ(stable, 3u) << "soft on the unstable plant (a − 1 = 1) grows; the others settle";
  const std::string md = report::compare_markdown(job, r);
  EXPECT_THAT(md, HasSubstr("| variant | scenario | stable = passed | "));
  EXPECT_THAT(md, HasSubstr("| stable = passed everywhere |"));
  EXPECT_THAT(md, ::testing::Not(HasSubstr("| passed |")));
  EXPECT_THAT(md, ::testing::Not(HasSubstr("passes everywhere")));
  EXPECT_THAT(md, HasSubstr("n = 1"));
  EXPECT_THAT(md, HasSubstr("on the worst of the 2 scenarios"));
  EXPECT_TRUE(report::compare_json(job, r)["passed_is_stable"].get<bool>());
  // One cell per row: the row "soft / unstable" says "no" once, not twice.
  EXPECT_THAT(md, HasSubstr("| soft | unstable | no | "));
  EXPECT_THAT(md, ::testing::Not(HasSubstr("| soft | unstable | no | no |")));
  // A bound makes them two verdicts again.
  const compose::CompareJob bounded = compose::prepare_compare(
      config_of(gains_grid("bounds = [\"state_deviation.x1.iae <= 0.4\"]\n")),
      test::real_plugins());
  const study::CompareResult b = compose::run_compare(bounded);
  const std::string md2 = report::compare_markdown(bounded, b);
  EXPECT_THAT(md2, HasSubstr("| variant | scenario | stable | passed | "));
  EXPECT_THAT(md2, HasSubstr("| stable everywhere | passes everywhere |"));
  EXPECT_FALSE(report::compare_json(bounded, b)["passed_is_stable"].get<bool>());
  // IAE of e^{−2t} is 0.5 > 0.4 and of e^{−4t} 0.25: soft fails the bound where it settles.
  EXPECT_TRUE(b.rows[0].stable());
  EXPECT_FALSE(b.rows[0].verdict->passed());
}

void expect_refused(const std::string& axes, const std::string& words) {
  try {
    (void)compose::prepare_compare(config_of(small_grid(axes)), test::real_plugins());
    ADD_FAILURE() << "accepted a grid that should be refused for " << words;
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(words));
  }
}

TEST(Compare, BadGridsAreRefusedByName) {
  expect_refused("", "no [compare] section");
  expect_refused("[compare]\nreaching = []\n", "compare.reaching: is an empty axis");
  expect_refused("[compare]\n[[compare.scenario]]\nname = \"a\"\n",
                 "give at least one design axis");
  expect_refused(
      "[compare]\n[[compare.reaching]]\nname = \"a\"\n[[compare.reaching]]\nname = \"a\"\n",
      "'a' is used twice");
  // An override of a key nothing reads: the grid stops, naming the cell and the nearest key.
  expect_refused(
      "[compare]\n[[compare.reaching]]\nname = \"typo\"\nset = { \"reaching.rhoo\" = 5.0 "
      "}\n",
      "unknown key 'rhoo'");
  expect_refused(
      "[compare]\n[[compare.reaching]]\nname = \"typo\"\nset = { "
      "\"plant.params.dB_L0\" = -0.2 }\n",
      "dB_L0");
  expect_refused("[compare]\n[[compare.reaching]]\nname = \"x\"\nunset = [\"reaching.nope\"]\n",
                 "no key 'reaching.nope'");
  expect_refused("[compare]\nrank_by = \"max_abs_error.q\"\n[[compare.reaching]]\nname = \"x\"\n",
                 "compare.rank_by");
  expect_refused("[compare]\n[[compare.reaching]]\nname = \"x/y\"\n", "cannot name a folder");
  expect_refused("[compare]\nrank = 1\n[[compare.reaching]]\nname = \"x\"\n",
                 "compare.rank: is not a setting");
  expect_refused("[compare]\n[[compare.reaching]]\nname = \"x\"\ntuned = true\n",
                 "has a [tune] section");
}

}  // namespace compare_test
}  // namespace
}  // namespace smc
