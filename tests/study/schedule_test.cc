// Gain scheduling through the study API on the maglev plugin: a schedule of one point is the
// trim it names, bit for bit, and schedule points out of order are refused, naming the point.
// A preparation from points the caller trimmed (compose's route) is the one that trims, and a
// redesign reuses the prepared points without trimming again.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/study/evaluate.h>
#include <string>

#include "support/real_plugins.h"

namespace smc {
namespace {
namespace schedule_test {

using ::testing::HasSubstr;

TrimSpec gap(double value) {
  TrimSpec spec;
  spec.fixed = {{"gap", value}};
  return spec;
}

study::ScheduleSpec on_gap(std::vector<TrimSpec> points) {
  study::ScheduleSpec s;
  s.on = ScheduleOn::kState;
  s.state = "gap";
  s.points = std::move(points);
  return s;
}

// plants/maglev/examples/hold.toml without a file, held at 10 mm from 11 mm.
study::Problem hold() {
  study::Problem p;
  p.designer = {"lqr", {}};
  p.designer.parameters.set("Q", Eigen::MatrixXd{{1e5, 0.0}, {0.0, 1.0}});
  p.law = {"exponential", {}};
  p.law.parameters.set("k", Eigen::VectorXd(Eigen::VectorXd::Constant(1, 1.0)));
  p.law.parameters.set("q", Eigen::VectorXd(Eigen::VectorXd::Constant(1, 20.0)));
  p.smoothing = {"saturation", {}};
  p.smoothing.parameters.set("delta", 0.05);
  p.simulation.t_final = 0.5;
  p.simulation.dt = 1e-4;
  p.simulation.control_period = 0.002;
  p.simulation.x0 = Eigen::Vector2d(0.011, 0.0);
  return p;
}

// Where two trajectories first differ, for the failure message.
std::string first_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return "sizes differ";
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      if (a(i, j) != b(i, j)) {
        return "first at row " + std::to_string(i) + ", column " + std::to_string(j) + ": " +
               std::to_string(a(i, j)) + " vs " + std::to_string(b(i, j)) + "; max |difference| " +
               std::to_string((a - b).cwiseAbs().maxCoeff());
      }
    }
  }
  return "none";
}

SimulationResult fly(const study::Problem& problem) {
  const study::PreparedProblem prepared(load_plant("maglev", {}, test::real_plugins()), problem);
  return study::evaluate(prepared, {}, study::Log::kTrajectory).result;
}

TEST(Schedule, OnePointIsTheTrimItNamesBitForBit) {
  study::Problem trimmed = hold();
  trimmed.trim = gap(0.010);
  const SimulationResult reference = fly(trimmed);
  ASSERT_TRUE(reference.completed()) << reference.message;
  ASSERT_GT(reference.trajectory.data.rows(), 100);
  // The ball is held near 10 mm: the trim is what was flown.
  const Eigen::Index last = reference.trajectory.data.rows() - 1;
  EXPECT_NEAR(reference.trajectory.data(last, 1), 0.010, 1e-4);

  // The same problem with the trim replaced by a schedule of that one point.
  study::Problem scheduled = hold();
  scheduled.schedule = on_gap({gap(0.010)});
  const SimulationResult one = fly(scheduled);
  ASSERT_TRUE(one.completed()) << one.message;
  EXPECT_TRUE(one.trajectory.data == reference.trajectory.data)
      << first_difference(one.trajectory.data, reference.trajectory.data);
  // What a difference is made of: the flown states and inputs apart from the sliding variable.
  const Eigen::Index s_col = 1 + 2 + 1;  // t, gap, velocity, current (commanded), s1, ...
  ASSERT_EQ(reference.trajectory.columns.at(static_cast<std::size_t>(s_col)), "s1");
  ASSERT_EQ(one.trajectory.data.cols(), reference.trajectory.data.cols());
  Eigen::MatrixXd a = one.trajectory.data, b = reference.trajectory.data;
  a.col(s_col).setZero();
  b.col(s_col).setZero();
  EXPECT_TRUE(a == b) << "apart from s1: " << first_difference(a, b);
  EXPECT_TRUE(one.trajectory.data.col(s_col).cwiseAbs() ==
              reference.trajectory.data.col(s_col).cwiseAbs());

  // And with the trim kept beside it.
  study::Problem both = trimmed;
  both.schedule = on_gap({gap(0.010)});
  const SimulationResult with_trim = fly(both);
  ASSERT_TRUE(with_trim.completed()) << with_trim.message;
  EXPECT_TRUE(with_trim.trajectory.data == reference.trajectory.data)
      << first_difference(with_trim.trajectory.data, reference.trajectory.data);
}

TEST(Schedule, PointsNotSortedAreRefusedNamingThePoint) {
  study::Problem p = hold();
  p.trim = gap(0.010);
  p.schedule = on_gap({gap(0.012), gap(0.008)});
  try {
    const study::PreparedProblem prepared(load_plant("maglev", {}, test::real_plugins()), p);
    FAIL() << "unsorted schedule points were accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("point 2"));
    EXPECT_THAT(e.what(), HasSubstr("0.008"));
    EXPECT_THAT(e.what(), HasSubstr("sort"));
  }
  // A point given twice is not increasing either.
  p.schedule = on_gap({gap(0.010), gap(0.010)});
  EXPECT_THROW((void)study::PreparedProblem(load_plant("maglev", {}, test::real_plugins()), p),
               InvalidArgument);
}

// Two design points about a trim between them.
study::Problem scheduled() {
  study::Problem p = hold();
  p.trim = gap(0.010);
  p.schedule = on_gap({gap(0.009), gap(0.011)});
  return p;
}

void expect_same_design(const Design& a, const Design& b) {
  EXPECT_TRUE(a.surface.G == b.surface.G);
  EXPECT_TRUE(a.L == b.L);
  EXPECT_TRUE(a.model.A == b.model.A);
  EXPECT_TRUE(a.model.B == b.model.B);
}

TEST(Prepared, PointsTrimmedByTheCallerAreThePreparationThatTrims) {
  const study::Problem p = scheduled();
  const LoadedPlant plant = load_plant("maglev", {}, test::real_plugins());
  const study::PreparedProblem trims(plant, p);
  const study::PreparedProblem given(plant, p, operating_model(*plant.plant, p.trim),
                                     study::schedule_points(p, *plant.plant));
  expect_same_design(trims.design(), given.design());
  ASSERT_EQ(trims.schedule().size(), 2u);
  ASSERT_EQ(given.schedule().size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(trims.schedule()[k].sigma, given.schedule()[k].sigma);
    expect_same_design(trims.schedule()[k].design, given.schedule()[k].design);
  }
  // The trimmed gaps are the points asked for, and the points differ from each other.
  EXPECT_NEAR(given.schedule()[0].sigma, 0.009, 1e-12);
  EXPECT_NEAR(given.schedule()[1].sigma, 0.011, 1e-12);
  EXPECT_FALSE(given.schedule()[0].design.model.A == given.schedule()[1].design.model.A);
  EXPECT_TRUE(given.problem().simulation.x_op == given.operating().point.x);
  const SimulationResult a = study::evaluate(trims, {}, study::Log::kTrajectory).result;
  const SimulationResult b = study::evaluate(given, {}, study::Log::kTrajectory).result;
  ASSERT_TRUE(a.completed()) << a.message;
  EXPECT_TRUE(a.trajectory.data == b.trajectory.data)
      << first_difference(a.trajectory.data, b.trajectory.data);
}

TEST(Prepared, TrimmedPointsThatDoNotMatchTheScheduleAreRefused) {
  const study::Problem p = scheduled();
  const LoadedPlant plant = load_plant("maglev", {}, test::real_plugins());
  std::vector<ScheduledDesign> one = study::schedule_points(p, *plant.plant);
  one.pop_back();
  try {
    const study::PreparedProblem prepared(plant, p, operating_model(*plant.plant, p.trim), one);
    FAIL() << "one trimmed point for a schedule of two was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("1 trimmed schedule points for a schedule of 2"));
  }
}

TEST(Prepared, ARedesignIsAFreshPreparationOfTheChangedProblem) {
  const study::Problem p = scheduled();
  const LoadedPlant plant = load_plant("maglev", {}, test::real_plugins());
  const study::PreparedProblem prepared(plant, p);
  // No change: the prepared design itself.
  const study::Redesign same = study::redesign(prepared, {});
  expect_same_design(same.design, prepared.design());
  // A change of the law: the same as preparing (and trimming) the changed problem anew.
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 35.0);
  const study::Redesign r = study::redesign(prepared, {{"reaching.q", q}});
  study::Problem changed = p;
  changed.law.parameters.set("q", q);
  const study::PreparedProblem fresh(plant, changed);
  expect_same_design(r.design, fresh.design());
  ASSERT_EQ(r.schedule.size(), fresh.schedule().size());
  for (std::size_t k = 0; k < r.schedule.size(); ++k) {
    expect_same_design(r.schedule[k].design, fresh.schedule()[k].design);
  }
  // The surface does not depend on q; the law's linear part does.
  EXPECT_TRUE(r.design.surface.G == prepared.design().surface.G);
  EXPECT_FALSE(r.design.L == prepared.design().L);
  EXPECT_TRUE(std::get<Eigen::VectorXd>(r.problem.law.parameters.at("q")) == q);
}

}  // namespace schedule_test
}  // namespace
}  // namespace smc
