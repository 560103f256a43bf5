// Gain scheduling through the study API on the maglev plugin: a schedule of one point is the
// trim it names, bit for bit, and schedule points out of order are refused, naming the point.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/study/evaluate.h>
#include <string>

namespace smc {
namespace {
namespace schedule_test {

using ::testing::HasSubstr;

PluginSearchPath plugins() {
  PluginSearchPath path;
  path.folders = {SMC_REAL_PLUGIN_DIR};
  return path;
}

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
  const study::PreparedProblem prepared(load_plant("maglev", {}, plugins()), problem);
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
    const study::PreparedProblem prepared(load_plant("maglev", {}, plugins()), p);
    FAIL() << "unsorted schedule points were accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("point 2"));
    EXPECT_THAT(e.what(), HasSubstr("0.008"));
    EXPECT_THAT(e.what(), HasSubstr("sort"));
  }
  // A point given twice is not increasing either.
  p.schedule = on_gap({gap(0.010), gap(0.010)});
  EXPECT_THROW((void)study::PreparedProblem(load_plant("maglev", {}, plugins()), p),
               InvalidArgument);
}

}  // namespace schedule_test
}  // namespace
}  // namespace smc
