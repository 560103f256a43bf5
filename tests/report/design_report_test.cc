// design_report.cc: what `smc design` prints (design_report.h), on the shipped example2.toml and
// a gain-scheduled maglev: the JSON parses back to the job's own matrices, its poles are the
// eigenvalues of the model it names, no NaN is passed on, and the text shows what it titles.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/compose/design_config.h>
#include <smc/report/design_report.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "support/expect.h"
#include "support/json_matrix.h"
#include "support/reference.h"

namespace smc {
namespace {
namespace report_design_report_test {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

const std::filesystem::path kProject(SMC_PROJECT_DIR);

compose::DesignJob design_of(const std::filesystem::path& file,
                             const std::vector<std::string>& overrides = {}) {
  PluginSearchPath path;
  path.folders = {SMC_REAL_PLUGIN_DIR};
  return compose::run_design(compose::load_config(file.string(), overrides), path);
}

const compose::DesignJob& example2() {
  static const compose::DesignJob job =
      design_of(kProject / "plants/aircraft_longitudinal/examples/example2.toml");
  return job;
}

// The JSON as a reader gets it: written as text and parsed back.
nlohmann::json round_trip(const nlohmann::json& j) {
  return nlohmann::json::parse(j.dump());
}

void expect_matrix(const nlohmann::json& j, const Eigen::MatrixXd& m, const std::string& what) {
  const Eigen::MatrixXd read = test::to_matrix(j);
  ASSERT_EQ(read.rows(), m.rows()) << what;
  ASSERT_EQ(read.cols(), m.cols()) << what;
  EXPECT_EQ(read, m) << what;  // JSON numbers keep every bit of a double.
}

// `p` sorted by real part, then imaginary part.
std::vector<std::complex<double>> sorted(const Eigen::VectorXcd& p) {
  std::vector<std::complex<double>> v(p.data(), p.data() + p.size());
  std::sort(v.begin(), v.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return v;
}

TEST(ReportDesignJson, ThePlantIsTheJobs) {
  const compose::DesignJob& job = example2();
  const nlohmann::json j = round_trip(report::design_json(job));
  EXPECT_EQ(j["plant"]["name"], "aircraft_longitudinal");
  EXPECT_EQ(j["plant"]["name"], job.plant.info.name);
  EXPECT_EQ(j["plant"]["version"], job.plant.info.version);
  EXPECT_EQ(j["plant"]["path"], job.plant.path.string());
  EXPECT_EQ(j["plant"]["states"].get<std::vector<std::string>>(), job.plant.info.state_names);
  EXPECT_EQ(j["plant"]["inputs"].get<std::vector<std::string>>(), job.plant.info.input_names);
}

TEST(ReportDesignJson, TheGainsAreTheDesignsMatrices) {
  const compose::DesignJob& job = example2();
  const Design& d = job.design;
  const nlohmann::json j = round_trip(report::design_json(job));
  expect_matrix(j["G"], d.surface.G, "G");
  expect_matrix(j["K"], d.surface.K, "K");
  expect_matrix(j["L"], d.L, "L");
  expect_matrix(j["T"], d.regular_form.T, "T");
  expect_matrix(j["B2"], d.regular_form.B2, "B2");
  expect_matrix(j["G_unit"], d.G_unit, "G_unit");
  EXPECT_EQ(j["reaching_law"], "unit_vector");
  EXPECT_EQ(j["surface"]["designer"], "lqr");
  // The law's own terms, each under its name.
  ASSERT_FALSE(d.law.matrices.empty());
  for (const LawMatrix& term : d.law.matrices) {
    ASSERT_TRUE(j.contains(term.name)) << term.name;
    expect_matrix(j[term.name], term.value, term.name);
  }
  for (const auto& [name, value] : d.law.scalars) {
    ASSERT_TRUE(j.contains(name)) << name;
    EXPECT_EQ(j[name].get<double>(), value) << name;
  }
  EXPECT_EQ(j["rho"].get<double>(), 10.0);  // example2.toml's rho.
  EXPECT_EQ(j["smoothing"]["kind"], "unit_vector_delta");
  EXPECT_EQ(j["smoothing"]["delta"].get<double>(), 0.5);
}

TEST(ReportDesignJson, TheGainsAreWhatTheConfigurationAsked) {
  const compose::DesignJob& job = example2();
  const nlohmann::json j = round_trip(report::design_json(job));
  const Eigen::MatrixXd G = test::to_matrix(j["G"]);
  const Eigen::MatrixXd L = test::to_matrix(j["L"]);
  const Eigen::MatrixXd& A = job.design.model.A;
  const Eigen::MatrixXd& B = job.design.model.B;
  // The closed loop of u = L x has the poles the JSON lists.
  const Eigen::VectorXcd eig = test::ref::eigenvalues(A + B * L);
  const Eigen::VectorXcd listed = test::to_poles(j["closed_loop_poles_linear"]);
  ASSERT_EQ(listed.size(), eig.size());
  const auto a = sorted(eig);
  const auto b = sorted(listed);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(std::abs(a[i] - b[i]), 0.0, 1e-8 * (1.0 + std::abs(a[i]))) << i;
  }
  // G (A + B L) = Lambda3* G with Lambda3* = diag(-3, -3) as example2.toml gives it.
  const Eigen::MatrixXd lhs = G * (A + B * L);
  const Eigen::MatrixXd rhs = -3.0 * G;
  EXPECT_LE((lhs - rhs).norm(), 1e-8 * (1.0 + rhs.norm()));
  // The sliding poles are n - m of them, in the open left half-plane.
  const Eigen::VectorXcd sliding = test::to_poles(j["sliding_poles"]);
  EXPECT_EQ(sliding.size(), A.rows() - B.cols());
  for (Eigen::Index i = 0; i < sliding.size(); ++i) EXPECT_LT(sliding(i).real(), 0.0);
}

TEST(ReportDesignJson, TheFeedforwardTracksTheConfiguredOutput) {
  const compose::DesignJob& job = example2();
  const nlohmann::json j = round_trip(report::design_json(job));
  ASSERT_TRUE(j.contains("feedforward"));
  ASSERT_TRUE(job.design.feedforward.has_value());
  EXPECT_EQ(j["feedforward"]["outputs"].get<std::vector<std::string>>(),
            std::vector<std::string>{"h"});
  expect_matrix(j["feedforward"]["F"], job.design.feedforward->F, "F");
  expect_matrix(j["feedforward"]["x_ss"], job.design.feedforward->x_ss, "x_ss");
}

TEST(ReportDesignJson, TheConfigurationIsTheOneUsed) {
  const compose::DesignJob& job = example2();
  const nlohmann::json j = round_trip(report::design_json(job));
  EXPECT_EQ(j["config"], job.config);
  EXPECT_EQ(j["config"]["reaching"]["rho"].get<double>(), 10.0);
  EXPECT_EQ(j["config"]["title"], "Paper example 2: altitude ramp tracking");
  EXPECT_EQ(j["config_source"], job.config_source);
  EXPECT_TRUE(contains(j["config_source"].get<std::string>(), "example2.toml"));
  EXPECT_FALSE(j.contains("schedule"));
}

TEST(ReportDesignJson, AnOverrideReachesTheJson) {
  const compose::DesignJob job = design_of(
      kProject / "plants/aircraft_longitudinal/examples/example2.toml", {"reaching.rho=4.5"});
  const nlohmann::json j = round_trip(report::design_json(job));
  EXPECT_EQ(j["rho"].get<double>(), 4.5);
  EXPECT_EQ(j["config"]["reaching"]["rho"].get<double>(), 4.5);
}

TEST(ReportDesignJson, ANonFiniteNumberIsNeverPassedOn) {
  compose::DesignJob job = example2();
  job.design.L(0, 1) = std::nan("");
  const std::string message = test::message_of([&] { (void)report::design_json(job); });
  EXPECT_TRUE(contains(message, "L")) << message;
  EXPECT_TRUE(contains(message, "non-finite")) << message;
  EXPECT_THROW((void)report::design_json(job), Error);
  compose::DesignJob infinite = example2();
  infinite.design.identity_residual = INFINITY;
  EXPECT_THROW((void)report::design_json(infinite), Error);
}

TEST(ReportDesignJson, AScheduleListsEachPoint) {
  const compose::DesignJob job =
      design_of(kProject / "plants/maglev/examples/large_range_scheduled.toml",
                {"schedule.points=[{ gap = 0.005 }, { gap = 0.009 }, { gap = 0.013 }]"});
  ASSERT_EQ(job.schedule.size(), 3u);
  const nlohmann::json j = round_trip(report::design_json(job));
  ASSERT_TRUE(j.contains("schedule"));
  EXPECT_EQ(j["schedule"]["variable"], "gap");
  const nlohmann::json& points = j["schedule"]["points"];
  ASSERT_EQ(points.size(), 3u);
  const std::vector<double> gaps = {0.005, 0.009, 0.013};
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    // σ is the point's gap, and its gains are that point's design.
    EXPECT_EQ(points[k]["sigma"].get<double>(), gaps[k]);
    expect_matrix(points[k]["G"], job.schedule[k].design.surface.G, "G");
    expect_matrix(points[k]["L"], job.schedule[k].design.L, "L");
  }
}

TEST(ReportPrintMatrix, EveryLabelAndEntryIsShown) {
  Eigen::MatrixXd M(2, 3);
  M << 1.5, -2.0, 0.25, 4.0, 5.0, -6.5;
  std::ostringstream out;
  report::print_matrix(out, "Gains", M, {"s1", "s2"}, {"alpha", "q", "theta"});
  const std::string text = out.str();
  EXPECT_EQ(text.rfind("  Gains:\n", 0), 0u) << text;
  for (const char* label : {"s1", "s2", "alpha", "q", "theta"}) {
    EXPECT_TRUE(contains(text, label)) << label << " in " << text;
  }
  for (const char* entry : {"1.5", "-2", "0.25", "4", "5", "-6.5"}) {
    EXPECT_TRUE(contains(text, entry)) << entry << " in " << text;
  }
  // The title, the column labels and one line per row.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2 + M.rows());
  // Each row's line starts with its label, and its entries follow in order.
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  std::getline(lines, line);
  std::getline(lines, line);
  EXPECT_TRUE(contains(line, "s1")) << line;
  EXPECT_LT(line.find("1.5"), line.find("-2"));
  EXPECT_LT(line.find("-2"), line.find("0.25"));
}

TEST(ReportPrintDesign, TheSummaryNamesThePlantTheGainsAndTheLaw) {
  const compose::DesignJob& job = example2();
  std::ostringstream out;
  report::print_design(out, job);
  const std::string text = out.str();
  EXPECT_TRUE(contains(text, job.config_source)) << text;
  EXPECT_TRUE(contains(text, "Paper example 2: altitude ramp tracking")) << text;
  EXPECT_TRUE(contains(text, "aircraft_longitudinal")) << text;
  for (const std::string& name : job.plant.info.state_names) {
    EXPECT_TRUE(contains(text, name)) << name;
  }
  for (const std::string& name : job.plant.info.input_names) {
    EXPECT_TRUE(contains(text, name)) << name;
  }
  EXPECT_TRUE(contains(text, "  G:\n")) << text;
  EXPECT_TRUE(contains(text, "  L:\n")) << text;
  EXPECT_TRUE(contains(text, "unit_vector")) << text;
  EXPECT_TRUE(contains(text, "lqr")) << text;
  EXPECT_TRUE(contains(text, "delta = 0.5")) << text;
  EXPECT_TRUE(contains(text, "F_F")) << text;  // example2 tracks h.
}

}  // namespace report_design_report_test
}  // namespace
}  // namespace smc
