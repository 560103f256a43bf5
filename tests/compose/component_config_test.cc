// component_config.cc: a TOML table read as a component's parameters (read_parameters), a
// component's error located at its key (located), and a member of a family found and built
// (find_configured, build_configured), as component_config.h states them.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/compose/component_config.h>

#include "support/expect.h"
#include "support/toml_at.h"

namespace smc {
namespace {
namespace compose_component_config_test {

using ::testing::HasSubstr;

ComponentInfo law_info() {
  ComponentInfo info;
  info.name = "toy";
  info.summary = "a law for the test";
  info.parameters = {{"k", ParameterKind::kScalar, "gain", "", 1.0},
                     {"lambda", ParameterKind::kVector, "poles", "1/s", std::nullopt},
                     {"Q", ParameterKind::kMatrix, "weight", "", std::nullopt},
                     {"poles", ParameterKind::kComplexVector, "poles", "1/s", std::nullopt}};
  return info;
}

// A family of one member whose build() refuses a negative k as a component would.
struct Toy {
  ComponentInfo info;
  double build(const ParameterSet& given, double scale) const {
    const ParameterSet p = resolve_parameters(info.parameters, given, info.name);
    if (p.scalar("k") < 0) throw ParameterError(info.name, "k", "must be >= 0");
    return scale * p.scalar("k");
  }
};

const std::string kText = R"(
[reaching]
law = "toy"
k = 2.5
lambda = [-3.0, -2.0]
Q = [[1.0, 0.0], [0.0, 4.0]]
poles = [-2.0, [-1.0, 1.5]]
)";

compose::Config sample(const std::string& text = kText) {
  return compose::Config::from_string(text, "<test>", ".");
}

TEST(ComposeComponentConfig, TheKeysAreTheParametersWithTheirKinds) {
  const compose::Config c = sample();
  const ParameterSet p = compose::read_parameters(c.top().table("reaching"), law_info(), {"law"});
  std::vector<std::string> names;
  for (const auto& [name, value] : p.values()) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"Q", "k", "lambda", "poles"}));  // Not "law".
  EXPECT_EQ(p.scalar("k"), 2.5);
  EXPECT_EQ(p.vector("lambda"), Eigen::Vector2d(-3.0, -2.0));
  EXPECT_EQ(p.matrix("Q"), (Eigen::Matrix2d() << 1.0, 0.0, 0.0, 4.0).finished());
  const Eigen::VectorXcd poles = p.complex_vector("poles");
  ASSERT_EQ(poles.size(), 2);
  EXPECT_EQ(poles(0), std::complex<double>(-2.0, 0.0));
  EXPECT_EQ(poles(1), std::complex<double>(-1.0, 1.5));
}

TEST(ComposeComponentConfig, AnAbsentKeyIsNotGiven) {
  const compose::Config c = sample("[reaching]\nk = 1.0\n");
  const ParameterSet p = compose::read_parameters(c.top().table("reaching"), law_info(), {});
  EXPECT_TRUE(p.has("k"));
  EXPECT_FALSE(p.has("lambda"));
  EXPECT_FALSE(p.has("poles"));
}

TEST(ComposeComponentConfig, AnUnknownKeyIsRefusedWithTheNearestName) {
  const std::string text = "[reaching]\nlamda = [1.0]\n";
  const compose::Config c = sample(text);
  const std::string message = test::message_of(
      [&] { (void)compose::read_parameters(c.top().table("reaching"), law_info(), {"law"}); });
  EXPECT_THAT(message, HasSubstr(test::toml_at(text, "lamda", "[1.0]") +
                                 ": unknown key 'lamda' in [reaching] (did you mean 'lambda'?)"));
  // The reserved keys and the parameters are the valid ones.
  for (const char* valid : {"law", "k", "lambda", "Q", "poles"}) {
    EXPECT_THAT(message, HasSubstr(valid));
  }
}

TEST(ComposeComponentConfig, AGainBeyondTheLimitIsRefusedAtItsKey) {
  const std::string text = "[reaching]\nlambda = [1.0, 2e16]\n";
  const compose::Config c = sample(text);
  const std::string message = test::message_of(
      [&] { (void)compose::read_parameters(c.top().table("reaching"), law_info(), {}); });
  EXPECT_THAT(message, HasSubstr(test::toml_at(text, "lambda", "[") + ": reaching.lambda"));
  const std::string big_pole = "[reaching]\npoles = [[-1.0, 2e16]]\n";
  EXPECT_THAT(test::message_of([&] {
                (void)compose::read_parameters(sample(big_pole).top().table("reaching"), law_info(),
                                               {});
              }),
              HasSubstr("reaching.poles"));
}

TEST(ComposeComponentConfig, AMalformedComplexEntryIsRefusedAtTheEntry) {
  const std::string text = "[reaching]\npoles = [-1.0, [1.0, 2.0, 3.0]]\n";
  const compose::Config c = sample(text);
  const std::string message = test::message_of(
      [&] { (void)compose::read_parameters(c.top().table("reaching"), law_info(), {}); });
  EXPECT_THAT(message, HasSubstr(test::toml_at(text, "poles", "[1.0, 2.0") +
                                 ": reaching.poles: each entry"));
}

TEST(ComposeComponentConfig, AComponentsErrorIsLocatedAtTheKeyItNames) {
  const compose::Config c = sample();
  const compose::Section s = c.top().table("reaching");
  const ConfigError e = compose::located(s, ParameterError("toy", "lambda", "must be negative"));
  EXPECT_EQ(std::string(e.what()),
            test::toml_at(kText, "lambda", "[-3.0") + ": reaching.lambda: must be negative");
  // A value of the wrong kind says what the key gave.
  const ConfigError kind =
      compose::located(s, ParameterKindError("toy", "k", "must be a list", "a number"));
  EXPECT_THAT(std::string(kind.what()), HasSubstr("reaching.k: must be a list, got "));
  EXPECT_THAT(std::string(kind.what()), HasSubstr("2.5"));
}

TEST(ComposeComponentConfig, AParameterOfAMissingSectionSaysTheSectionIsMissing) {
  const compose::Config c = sample("[plant]\nplugin = \"linear\"\n");
  const compose::Section absent = c.top().table("smoothing");
  const ConfigError e = compose::located(absent, ParameterError("toy", "delta", "is required"));
  EXPECT_THAT(std::string(e.what()), HasSubstr("[smoothing] is missing, and is required"));
}

TEST(ComposeComponentConfig, TheFamilyMemberIsFoundByNameOrRefusedWithTheList) {
  const std::vector<Toy> family = {Toy{law_info()}};
  const compose::Config c = sample();
  const compose::Section s = c.top().table("reaching");
  EXPECT_EQ(&compose::find_configured(s, "law", "other", family, "reaching law"), &family[0]);
  EXPECT_EQ(&compose::find_configured(s, "absent", "toy", family, "reaching law"), &family[0]);
  const std::string text = "[reaching]\nlaw = \"tyo\"\n";
  const compose::Config bad = sample(text);
  const std::string message = test::message_of([&] {
    (void)compose::find_configured(bad.top().table("reaching"), "law", "toy", family, "law");
  });
  EXPECT_THAT(message, HasSubstr(test::toml_at(text, "law", "\"tyo\"") + ": reaching.law"));
  EXPECT_THAT(message, HasSubstr("toy"));
}

TEST(ComposeComponentConfig, BuildConfiguredBuildsOrLocatesTheRefusal) {
  const Toy toy{law_info()};
  const compose::Config c = sample();
  EXPECT_EQ(compose::build_configured(c.top().table("reaching"), toy, {"law"}, 2.0), 5.0);
  const std::string text = "[reaching]\nk = -1.0\nlambda = [1.0]\nQ = [[1.0]]\npoles = [-1.0]\n";
  const compose::Config bad = sample(text);
  EXPECT_EQ(test::message_of([&] {
              (void)compose::build_configured(bad.top().table("reaching"), toy, {}, 1.0);
            }),
            test::toml_at(text, "k =", "-1.0") + ": reaching.k: must be >= 0");
  // A required parameter left out is named at the section.
  const compose::Config missing = sample("[reaching]\nk = 1.0\n");
  EXPECT_THAT(test::message_of([&] {
                (void)compose::build_configured(missing.top().table("reaching"), toy, {}, 1.0);
              }),
              HasSubstr("reaching.lambda: 'toy' needs parameter 'lambda'"));
}

}  // namespace compose_component_config_test
}  // namespace
}  // namespace smc
