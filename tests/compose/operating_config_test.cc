// operating_config.cc: [plant.trim] and [schedule] read into trim specifications and trimmed on
// the real maglev plugin (operating_config.h): the values are the text's, every refusal is
// located at the key (or table) the text gives, and the trimmed points are the maglev's own
// equilibria, i* = gap sqrt(mass g / k), computed here from the plant's documented defaults.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/compose/design_config.h>
#include <smc/compose/operating_config.h>
#include <cmath>
#include <filesystem>

#include "support/expect.h"
#include "support/toml_at.h"

namespace smc {
namespace {
namespace compose_operating_config_test {

// The maglev's defaults (plants/maglev/maglev.cc): its equilibrium current at a gap x is
// x sqrt(mass g / k).
constexpr double kMass = 0.068;
constexpr double kForce = 3.27e-5;
constexpr double kGravity = 9.81;
double equilibrium_current(double gap) {
  return gap * std::sqrt(kMass * kGravity / kForce);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Whether `message` is located at `at` ("source:L:C", toml_at()): "source:L:C: ...".
bool located(const std::string& message, const std::string& at) {
  return message.find(at + ": ") != std::string::npos;
}

// The value `name` holds in `list`, NaN when it is not there.
double value_of(const std::vector<std::pair<std::string, double>>& list, const std::string& name) {
  for (const auto& [key, value] : list) {
    if (key == name) return value;
  }
  return std::nan("");
}

// The maglev's metadata as documented, written out here.
PlantInfo maglev_info() {
  PlantInfo info;
  info.name = "maglev";
  info.state_names = {"gap", "velocity"};
  info.input_names = {"current"};
  return info;
}

compose::Config parse(const std::string& text) {
  return compose::Config::from_string(text, "<test>", ".");
}

compose::Section trim_of(const compose::Config& c) {
  return c.top().table("plant").table("trim");
}

std::string trim_refusal(const std::string& text) {
  const compose::Config c = parse(text);
  return test::message_of([&] { (void)compose::read_trim(trim_of(c), maglev_info()); });
}

TEST(ComposeOperatingConfig, WithoutPlantTrimThereIsNoTrim) {
  const compose::Config c = parse("[plant]\nplugin = \"maglev\"\n");
  EXPECT_FALSE(compose::read_trim(trim_of(c), maglev_info()).has_value());
}

TEST(ComposeOperatingConfig, TheTrimIsTheValuesOfTheText) {
  const compose::Config c = parse(
      "[plant]\nplugin = \"maglev\"\n[plant.trim]\ngap = 0.011\n"
      "[plant.trim.start]\ncurrent = 1.5\nvelocity = 0.25\n");
  const std::optional<TrimSpec> spec = compose::read_trim(trim_of(c), maglev_info());
  ASSERT_TRUE(spec.has_value());
  ASSERT_EQ(spec->fixed.size(), 1u);
  EXPECT_EQ(spec->fixed[0].first, "gap");
  EXPECT_EQ(spec->fixed[0].second, 0.011);
  ASSERT_EQ(spec->start.size(), 2u);
  EXPECT_EQ(value_of(spec->start, "current"), 1.5);
  EXPECT_EQ(value_of(spec->start, "velocity"), 0.25);
}

TEST(ComposeOperatingConfig, AnInputMayBeFixedToo) {
  const compose::Config c = parse("[plant.trim]\ncurrent = 1.25\n");
  const std::optional<TrimSpec> spec = compose::read_trim(trim_of(c), maglev_info());
  ASSERT_TRUE(spec.has_value());
  ASSERT_EQ(spec->fixed.size(), 1u);
  EXPECT_EQ(spec->fixed[0].first, "current");
  EXPECT_EQ(spec->fixed[0].second, 1.25);
  EXPECT_TRUE(spec->start.empty());
}

TEST(ComposeOperatingConfig, ANameThatIsNeitherStateNorInputIsRefusedWithTheNearest) {
  const std::string text = "[plant.trim]\ngapp = 0.011\n";
  const compose::Config c = parse(text);
  EXPECT_THROW((void)compose::read_trim(trim_of(c), maglev_info()), UnknownKeyError);
  const std::string message = trim_refusal(text);
  EXPECT_TRUE(located(message, test::toml_at(text, "gapp", "0.011"))) << message;
  EXPECT_TRUE(contains(message, "'gap'") || contains(message, "\"gap\"") ||
              contains(message, " gap"))
      << message;
}

TEST(ComposeOperatingConfig, AnUnknownGuessIsRefusedAtItsKey) {
  const std::string text = "[plant.trim]\ngap = 0.011\n[plant.trim.start]\ncurent = 1.0\n";
  const compose::Config c = parse(text);
  EXPECT_THROW((void)compose::read_trim(trim_of(c), maglev_info()), UnknownKeyError);
  const std::string message = trim_refusal(text);
  EXPECT_TRUE(located(message, test::toml_at(text, "curent", "1.0"))) << message;
  EXPECT_TRUE(contains(message, "current")) << message;
}

TEST(ComposeOperatingConfig, AValueThatIsNotAFiniteNumberIsRefusedAtTheValue) {
  for (const std::string value : {"\"high\"", "nan", "inf", "true", "[0.011]"}) {
    const std::string text = "[plant.trim]\ngap = " + value + "\n";
    const compose::Config c = parse(text);
    EXPECT_THROW((void)compose::read_trim(trim_of(c), maglev_info()), ConfigError) << value;
    const std::string message = trim_refusal(text);
    EXPECT_TRUE(located(message, test::toml_at(text, "gap =", value))) << message;
    EXPECT_TRUE(contains(message, "plant.trim.gap")) << message;
  }
  const std::string guess = "[plant.trim]\ngap = 0.011\n[plant.trim.start]\ncurrent = nan\n";
  const std::string message = trim_refusal(guess);
  EXPECT_TRUE(located(message, test::toml_at(guess, "current =", "nan"))) << message;
}

TEST(ComposeOperatingConfig, StartMustBeATable) {
  const std::string text = "[plant.trim]\ngap = 0.011\nstart = 1.0\n";
  const std::string message = trim_refusal(text);
  EXPECT_TRUE(located(message, test::toml_at(text, "start =", "1.0"))) << message;
  EXPECT_TRUE(contains(message, "table")) << message;
}

// On the real maglev plugin.
class ComposeOperatingModel : public ::testing::Test {
 protected:
  void SetUp() override {
    path_.folders = {SMC_REAL_PLUGIN_DIR};
    const compose::Config c = parse("[plant]\nplugin = \"maglev\"\n");
    plant_ = compose::load_configured_plant(c, c.top().table("plant"), path_);
    ASSERT_NE(plant_.plant, nullptr);
  }
  OperatingModel model_of(const std::string& text) {
    const compose::Config c = parse(text);
    const std::optional<TrimSpec> spec = compose::read_trim(trim_of(c), plant_.info);
    return compose::configured_operating_model(trim_of(c), *plant_.plant, spec);
  }
  std::string refusal(const std::string& text) {
    return test::message_of([&] { (void)model_of(text); });
  }
  PluginSearchPath path_;
  LoadedPlant plant_;
};

TEST_F(ComposeOperatingModel, TheMaglevInfoIsAsWrittenHere) {
  EXPECT_EQ(plant_.info.state_names, maglev_info().state_names);
  EXPECT_EQ(plant_.info.input_names, maglev_info().input_names);
}

TEST_F(ComposeOperatingModel, WithoutATrimThePointIsThePlantsOwn) {
  const OperatingModel m = model_of("[plant]\nplugin = \"maglev\"\n");
  EXPECT_FALSE(m.trim.has_value());
  const OperatingPoint own = plant_.plant->operating_point();
  EXPECT_EQ(m.point.x, own.x);
  EXPECT_EQ(m.point.u, own.u);
  // The default 8 mm, at its equilibrium current.
  EXPECT_EQ(m.point.x(0), 0.008);
  EXPECT_NEAR(m.point.u(0), equilibrium_current(0.008), 1e-12);
}

TEST_F(ComposeOperatingModel, ATrimIsTheEquilibriumAtTheFixedGap) {
  const double gap = 0.011;
  const OperatingModel m = model_of("[plant.trim]\ngap = 0.011\n");
  ASSERT_TRUE(m.trim.has_value());
  EXPECT_EQ(m.point.x(0), gap);  // Fixed values are held exactly.
  EXPECT_NEAR(m.point.x(1), 0.0, 1e-12);
  EXPECT_NEAR(m.point.u(0), equilibrium_current(gap), 1e-9 * equilibrium_current(gap));
  EXPECT_LE(m.trim->residual_norm, m.trim->tolerance);
  // The model is linearized there: A(1,0) = 2 g / x, B(1,0) = -2 g / i* (maglev.cc).
  EXPECT_NEAR(m.model.A(0, 1), 1.0, 1e-6);
  EXPECT_NEAR(m.model.A(1, 0), 2.0 * kGravity / gap, 1e-4 * 2.0 * kGravity / gap);
  EXPECT_NEAR(m.model.B(1, 0), -2.0 * kGravity / equilibrium_current(gap),
              1e-4 * 2.0 * kGravity / equilibrium_current(gap));
}

TEST_F(ComposeOperatingModel, AFixedCurrentGivesTheGapItHolds) {
  const double current = 1.25;
  const OperatingModel m = model_of("[plant.trim]\ncurrent = 1.25\n");
  ASSERT_TRUE(m.trim.has_value());
  EXPECT_EQ(m.point.u(0), current);
  EXPECT_NEAR(m.point.x(0), current / std::sqrt(kMass * kGravity / kForce), 1e-9);
}

TEST_F(ComposeOperatingModel, ASpecificationThePlantCannotTrimIsLocatedAtPlantTrim) {
  // Two values fixed where the maglev's one input allows one.
  const std::string two =
      "[plant]\nplugin = \"maglev\"\n[plant.trim]\ngap = 0.011\ncurrent = 1.0\n";
  EXPECT_THROW((void)model_of(two), ConfigError);
  const std::string message = refusal(two);
  EXPECT_EQ(message.rfind("<test>:3:", 0), 0u) << message;
  EXPECT_TRUE(contains(message, "[plant.trim]")) << message;
  // A fixed input beyond its limit (current_max = 3 A).
  const std::string beyond = "[plant]\nplugin = \"maglev\"\n[plant.trim]\ncurrent = 5.0\n";
  EXPECT_THROW((void)model_of(beyond), ConfigError);
  EXPECT_EQ(refusal(beyond).rfind("<test>:3:", 0), 0u) << refusal(beyond);
}

TEST_F(ComposeOperatingModel, NoEquilibriumIsADesignErrorLocatedAtPlantTrim) {
  // Without current nothing holds the ball up: dv/dt = g everywhere.
  const std::string text = "[plant]\nplugin = \"maglev\"\n[plant.trim]\ncurrent = 0.0\n";
  try {
    (void)model_of(text);
    ADD_FAILURE() << "no equilibrium, yet the trim was accepted";
  } catch (const DesignError& e) {
    EXPECT_EQ(e.stage(), DesignError::Stage::kTrim);
    EXPECT_EQ(std::string(e.what()).rfind("<test>:3:", 0), 0u) << e.what();
    EXPECT_TRUE(contains(e.what(), "[plant.trim]")) << e.what();
  }
}

// [schedule].
std::optional<study::ScheduleSpec> read_schedule(const std::string& text,
                                                 const std::vector<std::string>& tracked = {}) {
  const compose::Config c = parse(text);
  return compose::read_schedule(c.top().table("schedule"), trim_of(c), maglev_info(), tracked);
}

std::string schedule_refusal(const std::string& text,
                             const std::vector<std::string>& tracked = {}) {
  return test::message_of([&] { (void)read_schedule(text, tracked); });
}

TEST(ComposeOperatingSchedule, WithoutScheduleThereIsNone) {
  EXPECT_FALSE(read_schedule("[plant.trim]\ngap = 0.011\n").has_value());
}

TEST(ComposeOperatingSchedule, ThePointsAreTheTextsAndInheritOnlyTheGuesses) {
  const std::string text =
      "[plant.trim]\ngap = 0.011\n[plant.trim.start]\ncurrent = 1.5\nvelocity = 0.125\n"
      "[schedule]\nvariable = \"gap\"\n"
      "points = [{ gap = 0.003 }, { gap = 0.005, start = { velocity = 0.5 } }, "
      "{ current = 2.0 }]\n";
  const std::optional<study::ScheduleSpec> spec = read_schedule(text);
  ASSERT_TRUE(spec.has_value());
  EXPECT_EQ(spec->on, ScheduleOn::kState);
  EXPECT_EQ(spec->state, "gap");
  ASSERT_EQ(spec->points.size(), 3u);
  // Point 0: its own gap (not [plant.trim]'s), both guesses of [plant.trim.start].
  ASSERT_EQ(spec->points[0].fixed.size(), 1u);
  EXPECT_EQ(value_of(spec->points[0].fixed, "gap"), 0.003);
  EXPECT_EQ(spec->points[0].start.size(), 2u);
  EXPECT_EQ(value_of(spec->points[0].start, "current"), 1.5);
  EXPECT_EQ(value_of(spec->points[0].start, "velocity"), 0.125);
  // Point 1: its own velocity guess replaces the inherited one.
  EXPECT_EQ(value_of(spec->points[1].fixed, "gap"), 0.005);
  EXPECT_EQ(spec->points[1].start.size(), 2u);
  EXPECT_EQ(value_of(spec->points[1].start, "velocity"), 0.5);
  EXPECT_EQ(value_of(spec->points[1].start, "current"), 1.5);
  // Point 2 fixes the current: it is no longer a guess, and no gap is inherited.
  ASSERT_EQ(spec->points[2].fixed.size(), 1u);
  EXPECT_EQ(value_of(spec->points[2].fixed, "current"), 2.0);
  EXPECT_TRUE(std::isnan(value_of(spec->points[2].start, "current")));
  EXPECT_EQ(value_of(spec->points[2].start, "velocity"), 0.125);
}

TEST(ComposeOperatingSchedule, TheShippedScheduleIsReadAsWritten) {
  const std::filesystem::path file =
      std::filesystem::path(SMC_PROJECT_DIR) / "plants/maglev/examples/large_range_scheduled.toml";
  const compose::Config c = compose::Config::from_file(file);
  const std::optional<study::ScheduleSpec> spec = compose::read_schedule(
      c.top().table("schedule"), trim_of(c), maglev_info(), std::vector<std::string>{"gap"});
  ASSERT_TRUE(spec.has_value());
  ASSERT_EQ(spec->points.size(), 9u);  // 3 mm to 19 mm in steps of 2 mm.
  for (std::size_t k = 0; k < spec->points.size(); ++k) {
    ASSERT_EQ(spec->points[k].fixed.size(), 1u);
    EXPECT_NEAR(value_of(spec->points[k].fixed, "gap"), 0.003 + 0.002 * k, 1e-15);
  }
}

TEST(ComposeOperatingSchedule, ReferenceSchedulesOnTheCommandOfATrackedOutput) {
  const std::string text =
      "[schedule]\nvariable = \"reference\"\npoints = [{ gap = 0.003 }, { gap = 0.005 }]\n";
  const std::optional<study::ScheduleSpec> spec = read_schedule(text, {"gap"});
  ASSERT_TRUE(spec.has_value());
  EXPECT_EQ(spec->on, ScheduleOn::kReference);
  EXPECT_EQ(spec->points.size(), 2u);
  // Without a tracked output there is no command to schedule on.
  const std::string message = schedule_refusal(text);
  EXPECT_TRUE(located(message, test::toml_at(text, "variable", "\"reference\""))) << message;
  EXPECT_TRUE(contains(message, "schedule.variable")) << message;
}

TEST(ComposeOperatingSchedule, AnUnknownVariableIsRefusedWithTheNearest) {
  const std::string text =
      "[schedule]\nvariable = \"gapp\"\npoints = [{ gap = 0.003 }, { gap = 0.005 }]\n";
  EXPECT_THROW((void)read_schedule(text), ConfigError);
  const std::string message = schedule_refusal(text);
  EXPECT_TRUE(located(message, test::toml_at(text, "variable", "\"gapp\""))) << message;
  EXPECT_TRUE(contains(message, "gap")) << message;
  EXPECT_TRUE(contains(message, "velocity")) << message;  // The states are listed.
  // An input is not a scheduling variable either.
  const std::string input =
      "[schedule]\nvariable = \"current\"\npoints = [{ gap = 0.003 }, { gap = 0.005 }]\n";
  EXPECT_TRUE(located(schedule_refusal(input), test::toml_at(input, "variable", "\"current\"")))
      << schedule_refusal(input);
}

TEST(ComposeOperatingSchedule, FewerThanTwoPointsAreRefusedAtPoints) {
  for (const std::string points : {"[{ gap = 0.003 }]", "[]"}) {
    const std::string text = "[schedule]\nvariable = \"gap\"\npoints = " + points + "\n";
    const std::string message = schedule_refusal(text);
    EXPECT_TRUE(located(message, test::toml_at(text, "points", points))) << message;
    EXPECT_TRUE(contains(message, "schedule.points")) << message;
  }
  const std::string none = "[schedule]\nvariable = \"gap\"\n";
  const std::string message = schedule_refusal(none);
  EXPECT_TRUE(contains(message, "points")) << message;
  EXPECT_TRUE(located(message, test::toml_at(none, "variable", "\"gap\""))) << message;
}

TEST(ComposeOperatingSchedule, APointWithAnUnknownKeyIsRefusedAtTheKey) {
  const std::string text =
      "[schedule]\nvariable = \"gap\"\npoints = [{ gap = 0.003 }, { gapp = 0.005 }]\n";
  const std::string message = schedule_refusal(text);
  EXPECT_TRUE(located(message, test::toml_at(text, "points", "0.005"))) << message;
  EXPECT_TRUE(contains(message, "gapp")) << message;
  EXPECT_THROW((void)read_schedule(text), ConfigError);
}

TEST(ComposeOperatingSchedule, AnUnknownKeyOfScheduleIsRefused) {
  const std::string text =
      "[schedule]\nvariable = \"gap\"\npoints = [{ gap = 0.003 }, { gap = 0.005 }]\n"
      "pionts = 1\n";
  const std::string message = schedule_refusal(text);
  EXPECT_TRUE(located(message, test::toml_at(text, "pionts", "1"))) << message;
  EXPECT_TRUE(contains(message, "points")) << message;
}

class ComposeOperatingSchedulePoints : public ComposeOperatingModel {
 protected:
  std::vector<ScheduledDesign> points_of(const std::string& text) {
    const compose::Config c = parse(text);
    study::Problem problem;
    problem.schedule = compose::read_schedule(c.top().table("schedule"), trim_of(c), plant_.info,
                                              problem.tracked_outputs);
    return compose::configured_schedule_points(c.top().table("schedule"), problem, *plant_.plant);
  }
};

TEST_F(ComposeOperatingSchedulePoints, WithoutAScheduleThereAreNoPoints) {
  EXPECT_TRUE(points_of("[plant]\nplugin = \"maglev\"\n").empty());
}

TEST_F(ComposeOperatingSchedulePoints, EachPointIsTheEquilibriumAtItsGap) {
  const std::vector<double> gaps = {0.004, 0.008, 0.012};
  const std::vector<ScheduledDesign> points = points_of(
      "[schedule]\nvariable = \"gap\"\n"
      "points = [{ gap = 0.004 }, { gap = 0.008 }, { gap = 0.012 }]\n");
  ASSERT_EQ(points.size(), gaps.size());
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    EXPECT_EQ(points[k].sigma, gaps[k]);  // σ is the scheduling state's trimmed value.
    EXPECT_EQ(points[k].point.point.x(0), gaps[k]);
    EXPECT_NEAR(points[k].point.point.u(0), equilibrium_current(gaps[k]),
                1e-9 * equilibrium_current(gaps[k]));
    EXPECT_TRUE(points[k].point.trim.has_value());
  }
}

TEST_F(ComposeOperatingSchedulePoints, PointsNotSortedByTheVariableAreRefusedAtPoints) {
  const std::string text =
      "[schedule]\nvariable = \"gap\"\npoints = [{ gap = 0.008 }, { gap = 0.004 }]\n";
  const std::string message = test::message_of([&] { (void)points_of(text); });
  EXPECT_TRUE(located(message, test::toml_at(text, "points", "[{"))) << message;
  EXPECT_TRUE(contains(message, "schedule.points")) << message;
  EXPECT_THROW((void)points_of(text), ConfigError);
}

TEST_F(ComposeOperatingSchedulePoints, APointThatCannotBeTrimmedIsRefusedAtItsTable) {
  // The second point fixes the current beyond its 3 A limit.
  const std::string text =
      "[schedule]\nvariable = \"gap\"\npoints = [{ gap = 0.004 }, { current = 5.0 }]\n";
  const std::string message = test::message_of([&] { (void)points_of(text); });
  EXPECT_EQ(message.rfind("<test>:3:", 0), 0u) << message;
  EXPECT_TRUE(contains(message, "schedule.points[1]")) << message;
  EXPECT_THROW((void)points_of(text), ConfigError);
}

}  // namespace compose_operating_config_test
}  // namespace
}  // namespace smc
