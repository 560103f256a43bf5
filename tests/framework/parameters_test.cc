// Tests of smc::resolve_parameters, smc::ParameterSet and the name-suggestion helpers of
// nearest.h.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/base/nearest.h>
#include <smc/core/parameters.h>
#include <support/expect.h>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace smc {
namespace {
namespace parameters_test {

using smc::test::message_of;

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

std::vector<ParameterSpec> specs() {
  std::vector<ParameterSpec> s;
  s.push_back({"mass", ParameterKind::kScalar, "vehicle mass", "kg", ParameterValue(2.5)});
  s.push_back({"gains", ParameterKind::kVector, "loop gains", "",
               ParameterValue(Eigen::VectorXd(Eigen::Vector3d(1.0, 2.0, 3.0)))});
  s.push_back({"stiffness", ParameterKind::kMatrix, "stiffness matrix", "N/m", std::nullopt});
  s.push_back({"labels", ParameterKind::kStrings, "", "",
               ParameterValue(std::vector<std::string>{"a", "b"})});
  return s;
}

ParameterSet with_required() {
  ParameterSet given;
  given.set("stiffness", Eigen::MatrixXd(Eigen::Matrix2d::Identity() * 4.0));
  return given;
}

TEST(ResolveParameters, DefaultsAreFilledAndGivenValuesKept) {
  const ParameterSet r = resolve_parameters(specs(), with_required(), "cart");
  EXPECT_EQ(r.values().size(), 4u);
  EXPECT_EQ(r.scalar("mass"), 2.5);
  EXPECT_EQ(r.vector("gains"), Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(r.matrix("stiffness"), Eigen::MatrixXd(Eigen::Matrix2d::Identity() * 4.0));
  EXPECT_EQ(r.strings("labels"), (std::vector<std::string>{"a", "b"}));

  ParameterSet given = with_required();
  given.set("mass", 7.0);
  given.set("labels", std::vector<std::string>{"x"});
  const ParameterSet r2 = resolve_parameters(specs(), given, "cart");
  EXPECT_EQ(r2.scalar("mass"), 7.0);
  EXPECT_EQ(r2.strings("labels"), std::vector<std::string>{"x"});
  EXPECT_EQ(r2.vector("gains"), Eigen::Vector3d(1.0, 2.0, 3.0));
}

TEST(ResolveParameters, UnknownNameSuggestsTheNearest) {
  ParameterSet given = with_required();
  given.set("mas", 1.0);
  EXPECT_THROW(resolve_parameters(specs(), given, "cart"), InvalidArgument);
  const std::string msg = message_of([&] { resolve_parameters(specs(), given, "cart"); });
  EXPECT_TRUE(contains(msg, "'mas'")) << msg;
  EXPECT_TRUE(contains(msg, "did you mean 'mass'")) << msg;
  EXPECT_TRUE(contains(msg, "'cart' has no parameter")) << msg;
  // The known names are listed.
  EXPECT_TRUE(contains(msg, "stiffness")) << msg;
  EXPECT_TRUE(contains(msg, "labels")) << msg;

  ParameterSet typo = with_required();
  typo.set("stifness", Eigen::MatrixXd(Eigen::MatrixXd::Identity(2, 2)));
  const std::string tmsg = message_of([&] { resolve_parameters(specs(), typo, "cart"); });
  EXPECT_TRUE(contains(tmsg, "did you mean 'stiffness'")) << tmsg;

  // Nothing close: no suggestion.
  ParameterSet far = with_required();
  far.set("temperature_offset", 1.0);
  const std::string fmsg = message_of([&] { resolve_parameters(specs(), far, "cart"); });
  EXPECT_TRUE(contains(fmsg, "temperature_offset")) << fmsg;
  EXPECT_FALSE(contains(fmsg, "did you mean")) << fmsg;

  // A plant without parameters says so.
  ParameterSet any;
  any.set("x", 1.0);
  const std::string nmsg = message_of([&] { resolve_parameters({}, any, "bare"); });
  EXPECT_TRUE(contains(nmsg, "(none)")) << nmsg;
}

TEST(ResolveParameters, MissingRequiredIsNamed) {
  EXPECT_THROW(resolve_parameters(specs(), ParameterSet(), "cart"), InvalidArgument);
  const std::string msg = message_of([&] { resolve_parameters(specs(), ParameterSet(), "cart"); });
  EXPECT_TRUE(contains(msg, "'stiffness'")) << msg;
  EXPECT_TRUE(contains(msg, "matrix")) << msg;
  EXPECT_TRUE(contains(msg, "stiffness matrix")) << msg;  // the description
  EXPECT_FALSE(contains(msg, "'mass'")) << msg;           // has a default
}

TEST(ResolveParameters, KindMismatchIsRefused) {
  ParameterSet given = with_required();
  given.set("mass", Eigen::VectorXd(Eigen::Vector2d(1.0, 2.0)));
  const std::string msg = message_of([&] { resolve_parameters(specs(), given, "cart"); });
  EXPECT_TRUE(contains(msg, "'mass'")) << msg;
  EXPECT_TRUE(contains(msg, "must be a scalar, got a list of 2 numbers")) << msg;
  EXPECT_THROW(resolve_parameters(specs(), given, "cart"), InvalidArgument);
  // Typed: a configuration reader ends the message with what its user wrote.
  try {
    resolve_parameters(specs(), given, "cart");
    ADD_FAILURE() << "a vector for a scalar was not refused";
  } catch (const ParameterKindError& e) {
    EXPECT_EQ(e.requirement(), "parameter 'mass' of 'cart' must be a scalar");
    EXPECT_EQ(e.parameter(), "mass");
  }

  ParameterSet strings_for_vector = with_required();
  strings_for_vector.set("gains", std::vector<std::string>{"1"});
  const std::string smsg =
      message_of([&] { resolve_parameters(specs(), strings_for_vector, "cart"); });
  EXPECT_TRUE(contains(smsg, "must be a vector, got the string \"1\"")) << smsg;

  ParameterSet matrix_for_vector = with_required();
  matrix_for_vector.set("gains", Eigen::MatrixXd(Eigen::MatrixXd::Ones(2, 2)));
  EXPECT_THROW(resolve_parameters(specs(), matrix_for_vector, "cart"), InvalidArgument);

  ParameterSet scalar_for_strings = with_required();
  scalar_for_strings.set("labels", 1.0);
  EXPECT_THROW(resolve_parameters(specs(), scalar_for_strings, "cart"), InvalidArgument);
}

TEST(ResolveParameters, NonFiniteIsRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  ParameterSet s1 = with_required();
  s1.set("mass", nan);
  const std::string msg = message_of([&] { resolve_parameters(specs(), s1, "cart"); });
  EXPECT_TRUE(contains(msg, "'mass'")) << msg;
  EXPECT_TRUE(contains(msg, "NaN")) << msg;
  EXPECT_THROW(resolve_parameters(specs(), s1, "cart"), InvalidArgument);

  ParameterSet s2 = with_required();
  s2.set("gains", Eigen::VectorXd(Eigen::Vector2d(1.0, inf)));
  EXPECT_THROW(resolve_parameters(specs(), s2, "cart"), InvalidArgument);

  ParameterSet s3;
  Eigen::MatrixXd k = Eigen::MatrixXd::Identity(2, 2);
  k(1, 0) = nan;
  s3.set("stiffness", k);
  EXPECT_THROW(resolve_parameters(specs(), s3, "cart"), InvalidArgument);
}

TEST(ResolveParameters, VectorAndScalarAcceptedForMatrixKind) {
  ParameterSet given;
  given.set("stiffness", Eigen::VectorXd(Eigen::Vector3d(4.0, 5.0, 6.0)));
  const ParameterSet r = resolve_parameters(specs(), given, "cart");
  const Eigen::MatrixXd& k = r.matrix("stiffness");
  ASSERT_EQ(k.rows(), 3);
  ASSERT_EQ(k.cols(), 1);
  EXPECT_EQ(k(0, 0), 4.0);
  EXPECT_EQ(k(1, 0), 5.0);
  EXPECT_EQ(k(2, 0), 6.0);
  EXPECT_EQ(kind_of(r.at("stiffness")), ParameterKind::kMatrix);

  ParameterSet scalar;
  scalar.set("stiffness", 9.0);
  const ParameterSet rs = resolve_parameters(specs(), scalar, "cart");
  ASSERT_EQ(rs.matrix("stiffness").size(), 1);
  EXPECT_EQ(rs.matrix("stiffness")(0, 0), 9.0);
}

TEST(ParameterSet, AccessorsNameTheProblem) {
  ParameterSet s;
  s.set("alpha", 1.0);
  s.set("beta", Eigen::VectorXd(Eigen::Vector2d(1.0, 2.0)));
  EXPECT_TRUE(s.has("alpha"));
  EXPECT_FALSE(s.has("gamma"));
  EXPECT_THROW(s.vector("alpha"), InvalidArgument);
  const std::string msg = message_of([&] { s.vector("alpha"); });
  EXPECT_TRUE(contains(msg, "'alpha' is a scalar, but a vector was asked for")) << msg;
  const std::string mmsg = message_of([&] { s.matrix("beta"); });
  EXPECT_TRUE(contains(mmsg, "'beta' is a vector, but a matrix was asked for")) << mmsg;
  EXPECT_THROW(s.at("alpah"), InvalidArgument);
  const std::string amsg = message_of([&] { s.scalar("alpah"); });
  EXPECT_TRUE(contains(amsg, "did you mean 'alpha'")) << amsg;
  EXPECT_TRUE(contains(amsg, "known: alpha, beta")) << amsg;
  EXPECT_THROW(s.strings("alpha"), InvalidArgument);
}

TEST(ParameterKind, NamesAndKindOf) {
  EXPECT_STREQ(to_string(ParameterKind::kScalar), "scalar");
  EXPECT_STREQ(to_string(ParameterKind::kVector), "vector");
  EXPECT_STREQ(to_string(ParameterKind::kMatrix), "matrix");
  EXPECT_STREQ(to_string(ParameterKind::kStrings), "string list");
  EXPECT_EQ(kind_of(ParameterValue(1.0)), ParameterKind::kScalar);
  EXPECT_EQ(kind_of(ParameterValue(Eigen::VectorXd(2))), ParameterKind::kVector);
  EXPECT_EQ(kind_of(ParameterValue(Eigen::MatrixXd(2, 2))), ParameterKind::kMatrix);
  EXPECT_EQ(kind_of(ParameterValue(std::vector<std::string>{})), ParameterKind::kStrings);
}

// Independent Levenshtein distance: memoized recursion on prefixes.
std::size_t levenshtein(const std::string& a, const std::string& b) {
  std::vector<std::vector<long>> memo(a.size() + 1, std::vector<long>(b.size() + 1, -1));
  std::function<long(std::size_t, std::size_t)> d = [&](std::size_t i, std::size_t j) -> long {
    if (i == 0) return static_cast<long>(j);
    if (j == 0) return static_cast<long>(i);
    long& m = memo[i][j];
    if (m >= 0) return m;
    m = std::min({d(i - 1, j) + 1, d(i, j - 1) + 1, d(i - 1, j - 1) + (a[i - 1] != b[j - 1])});
    return m;
  };
  return static_cast<std::size_t>(d(a.size(), b.size()));
}

TEST(Nearest, EditDistanceBasics) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2u);
  EXPECT_EQ(edit_distance("same", "same"), 0u);
  // Against the independent recursion on random strings over a small alphabet.
  std::mt19937 gen(6);
  std::uniform_int_distribution<int> len(0, 9), letter(0, 3);
  for (int trial = 0; trial < 300; ++trial) {
    std::string a, b;
    for (int i = len(gen); i > 0; --i) a += static_cast<char>('a' + letter(gen));
    for (int i = len(gen); i > 0; --i) b += static_cast<char>('a' + letter(gen));
    const std::size_t d = edit_distance(a, b);
    ASSERT_EQ(d, levenshtein(a, b)) << "'" << a << "' vs '" << b << "'";
    EXPECT_EQ(d, edit_distance(b, a));
    EXPECT_LE(d, std::max(a.size(), b.size()));
  }
}

TEST(Nearest, SuggestionsAndJoin) {
  const std::vector<std::string> names = {"mass", "stiffness", "damping", "length"};
  EXPECT_EQ(nearest("mass", names), "mass");
  EXPECT_EQ(nearest("mas", names), "mass");
  EXPECT_EQ(nearest("dampnig", names), "damping");
  EXPECT_EQ(nearest("lenght", names), "length");
  EXPECT_EQ(nearest("Stiffness", names), "stiffness");
  EXPECT_EQ(nearest("completely_different", names), "");
  EXPECT_EQ(nearest("mass", {}), "");
  EXPECT_EQ(did_you_mean("dampin", names), " (did you mean 'damping'?)");
  EXPECT_EQ(did_you_mean("xyzzy_plugh", names), "");
  EXPECT_EQ(join({"a", "b", "c"}), "a, b, c");
  EXPECT_EQ(join({"a", "b"}, "|"), "a|b");
  EXPECT_EQ(join({"only"}), "only");
  EXPECT_EQ(join({}), "");
}

}  // namespace parameters_test
}  // namespace
}  // namespace smc
