// What `smc trim` and `smc design` print of a trimmed point: a fixed value as given, a trimmed
// value that is 0 within the residual as 0.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/format.h>
#include <smc/core/operating_model.h>
#include <support/flexible_arm.h>
#include <sstream>
#include <string>
#include <utility>

#include <smc/report/operating_report.h>

namespace smc {
namespace {
namespace trim_report_test {

using ::testing::EndsWith;
using ::testing::HasSubstr;

// The line of `name` in the printout.
std::string line_of(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("  " + name + " ", 0) == 0) return line;
  }
  ADD_FAILURE() << "no line for " << name << " in\n" << text;
  return "";
}

// Both fixed values have more digits than the trimmed values' 10. The searches end with
// velocities of 1e-17, where the point with them exactly 0 is still accepted.
TEST(TrimReport, FixedValuesAsGivenAndTrimmedZerosAsZero) {
  test::FlexibleArm arm;
  arm.configure({});
  for (const auto& [q1, given] : {std::pair{0.5235987755983, std::string("0.5235987755983")},
                                  std::pair{1.23456789012345, std::string("1.23456789012345")}}) {
    SCOPED_TRACE(given);
    const OperatingModel op = operating_model(arm, TrimSpec{{{"q1", q1}}, {}});
    ASSERT_TRUE(op.trim.has_value());
    std::ostringstream out;
    report::print_operating_point(out, op, arm.info());
    const std::string text = out.str();
    EXPECT_THAT(line_of(text, "q1"), EndsWith(" " + given + " rad"));
    EXPECT_THAT(line_of(text, "q1dot"), EndsWith(" 0 rad/s   (trimmed)"));
    EXPECT_THAT(line_of(text, "q2dot"), EndsWith(" 0 rad/s   (trimmed)"));
    EXPECT_EQ(op.point.x(1), 0.0);
    EXPECT_EQ(op.point.x(3), 0.0);
    // u* = m g l sin q1 to the 10 digits printed.
    EXPECT_THAT(line_of(text, "u"),
                HasSubstr(" " + format_number(test::FlexibleArm::kMgl * std::sin(q1), 10) +
                          " N·m   (trimmed)"));
    EXPECT_THAT(text, HasSubstr("residual      max |f| = "));
    // The residual is that of the printed point, within its tolerance.
    Eigen::VectorXd f(4);
    arm.derivatives(0.0, op.point.x, op.point.u, f);
    EXPECT_EQ(f, op.trim->residual);
    EXPECT_LE(f.cwiseAbs().maxCoeff(), op.trim->tolerance);
    const nlohmann::json j = report::operating_point_json(op, arm.info());
    EXPECT_EQ(j["x"]["q1"].get<double>(), q1);
    EXPECT_EQ(j["x"]["q1dot"].get<double>(), 0.0);
  }
}

}  // namespace trim_report_test
}  // namespace
}  // namespace smc
