// What a configuration error says about the value it refuses: what the user wrote (a word,
// nothing, an overflowing number, a quoted number, a malformed list) and where (the --set that
// gave it, an element's --set, a keyword argument that set a whole table, the file's line).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <smc/base/format.h>
#include <smc/compose/config.h>
#include <smc/compose/run_options.h>
#include <smc/compose/value_text.h>

#include "support/expect.h"

namespace smc {
namespace {
namespace config_messages_test {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

// rho on line 3, column 7; t_final on line 5, column 11.
const char* const kText = R"(
[reaching]
rho = "1.0"
[simulation]
t_final = 15.0
dt = 0.001
lambda = [-3.0, -2.0]
)";

compose::Config sample() {
  return compose::Config::from_string(kText, "<test>", ".");
}

// The message of reading `key` of [section] as a number after `--set assignment`.
std::string number_after(const std::string& assignment, const std::string& key = "reaching.rho") {
  compose::Config c = sample();
  c.apply_override(assignment);
  const std::size_t dot = key.find('.');
  const compose::Section s = c.top().table(key.substr(0, dot));
  return test::message_of([&] { (void)s.number(key.substr(dot + 1)); });
}

TEST(ConfigMessages, ASetValueTomlCannotReadIsNamedAsWhatItWas) {
  EXPECT_EQ(number_after("reaching.rho=abc"),
            "--set reaching.rho=abc: reaching.rho: must be a number, got the word 'abc' "
            "(unquoted text that is not a number, read as a string)");
  EXPECT_EQ(number_after("reaching.rho="),
            "--set reaching.rho=: reaching.rho: must be a number, got nothing (there is no value "
            "after '=')");
  EXPECT_THAT(number_after("reaching.rho=  "), HasSubstr("got nothing"));
  EXPECT_THAT(number_after("reaching.rho=1e400"),
              HasSubstr("got '1e400', a number that overflows a double"));
  EXPECT_THAT(number_after("reaching.rho=-1_0e999"), HasSubstr("overflows a double"));
  EXPECT_THAT(number_after("reaching.rho=01"), HasSubstr("got '01', a number TOML cannot read ("));
  EXPECT_THAT(number_after("reaching.rho=[1, 2"),
              HasSubstr("got '[1, 2', a list that is not valid TOML ("));
  EXPECT_THAT(number_after("reaching.rho={a = 1"), HasSubstr("a table that is not valid TOML"));
  EXPECT_THAT(number_after("reaching.rho=\"abc"),
              HasSubstr("a quoted string that is not valid TOML"));
  // TOML the parser reads describes itself.
  EXPECT_THAT(number_after("reaching.rho=\"2.5\""),
              HasSubstr("got the quoted string \"2.5\" (a number is written without quotes: 2.5)"));
  EXPECT_THAT(number_after("reaching.rho=[1, 2]"), HasSubstr("got a list of 2 numbers"));
  EXPECT_THAT(number_after("reaching.rho=[[1, 2], [3, 4], [5, 6]]"), HasSubstr("got a 3x2 matrix"));
  EXPECT_THAT(number_after("reaching.rho=true"), HasSubstr("got the boolean true"));
  EXPECT_THAT(number_after("reaching.rho={a = 1}"), HasSubstr("got a table"));
  // A later TOML value of the key forgets what the first one was.
  compose::Config c = sample();
  c.apply_override("reaching.rho=abc");
  c.apply_override("reaching.rho=[]");
  EXPECT_THAT(test::message_of([&] { (void)c.top().table("reaching").number("rho"); }),
              HasSubstr("got an empty list"));
}

TEST(ConfigMessages, AQuotedNumberInTheFileIsNamedAtItsLine) {
  const compose::Config c = sample();
  EXPECT_EQ(test::message_of([&] { (void)c.top().table("reaching").number("rho"); }),
            "<test>:3:7: reaching.rho: must be a number, got the quoted string \"1.0\" (a number "
            "is written without quotes: 1.0)");
}

TEST(ConfigMessages, ACheckAgainstAKeyASetChangedNamesThatSet) {
  const std::string message = "15 is not a whole number of steps dt = 0.0007";
  compose::Config c = sample();
  EXPECT_THAT(c.top().table("simulation").error("t_final", message).what(),
              StartsWith("<test>:5:11: simulation.t_final: "));
  c.apply_override("simulation.dt=0.0007");
  EXPECT_THAT(c.top().table("simulation").error("t_final", message).what(),
              StartsWith("--set simulation.dt=0.0007: simulation.t_final: 15 is not"));
  // The same for a message about the section (t_final left to its default).
  EXPECT_THAT(c.top()
                  .table("simulation")
                  .error("t_final = 10 is not a whole number of steps dt = 0.0007")
                  .what(),
              StartsWith("--set simulation.dt=0.0007: [simulation]: t_final = 10"));
  // Only a whole word names a key, and a plain word only as a key: "dt_max" and "dt" in prose
  // do not name dt; "simulation.dt" and "'dt'" do.
  for (const char* prose : {"above dt_max", "the dt is too coarse"}) {
    EXPECT_THAT(c.top().table("simulation").error("t_final", prose).what(),
                StartsWith("<test>:5:11: "))
        << prose;
  }
  for (const char* named : {"above simulation.dt", "see 'dt'"}) {
    EXPECT_THAT(c.top().table("simulation").error("t_final", named).what(),
                StartsWith("--set simulation.dt=0.0007: "))
        << named;
  }
}

TEST(ConfigMessages, AnElementOrAWholeTableSetIsBlamedOnItsSet) {
  compose::Config c = sample();
  c.apply_override("simulation.lambda[1]=abc");
  const compose::Section s = c.top().table("simulation");
  EXPECT_EQ(test::message_of([&] { (void)compose::to_parameter(s, "lambda"); }),
            "--set simulation.lambda[1]=abc: simulation.lambda: entry 2 is the string \"abc\" "
            "among numbers; a list holds only numbers (or rows) or only strings");
  // A keyword argument reaching={"rho": ...} sets the table whole.
  compose::Config d = sample();
  d.set("reaching", toml::table{{"rho", "abc"}}, "keyword argument reaching");
  EXPECT_EQ(d.top().table("reaching").location("rho").str(), "keyword argument reaching");
  EXPECT_THAT(d.top().table("reaching").error("bad").what(),
              StartsWith("keyword argument reaching: [reaching]: bad"));
  // A table only --set made names that --set, not the file.
  compose::Config e = sample();
  e.apply_override("plant.params.k=-1");
  EXPECT_THAT(e.top().table("plant").table("params").error("refused").what(),
              StartsWith("--set plant.params.k=-1: [plant.params]: refused"));
}

TEST(ConfigMessages, AMixedListNamesTheOddEntry) {
  const auto refused = [](const std::string& list) {
    compose::Config c = compose::Config::from_string("[p]\nx = " + list + "\n", "<m>", ".");
    return test::message_of([&] { (void)compose::to_parameter(c.top().table("p"), "x"); });
  };
  EXPECT_THAT(refused("[\"a\", \"b\", 1]"),
              HasSubstr("<m>:2:16: p.x: entry 3 is the number 1 among strings"));
  EXPECT_THAT(refused("[1, 2, \"c\"]"),
              HasSubstr("<m>:2:12: p.x: entry 3 is the string \"c\" among numbers"));
}

TEST(ConfigMessages, APlantsRefusalNamesTheKeyItMentions) {
  const compose::Config c =
      compose::Config::from_string("[params]\nc = 1.0\nk = 2.0\nmass = 3.0\n", "<p>", ".");
  const compose::Section p = c.top().table("params");
  EXPECT_EQ(p.key_named_in("k and c must be >= 0"), "k");
  EXPECT_EQ(p.key_named_in("mass = -1 kg: the ball mass must be > 0"), "mass");
  EXPECT_EQ(p.key_named_in("the gap in kg, check the masses"), std::nullopt);
}

// The message of reading [simulation] of `c` for a plant of `states` states and one input.
std::string simulation_refusal(const compose::Config& c, int states = 1) {
  PlantInfo info;
  for (int i = 0; i < states; ++i) info.state_names.push_back("x" + std::to_string(i + 1));
  info.input_names = {"u"};
  SimulationOptions o;
  return test::message_of(
      [&] { compose::read_simulation(c.top().table("simulation"), info, 0, o); });
}

// The core names the option it refuses by its fields (ParameterError's component and
// parameter); the reader puts the location of that key in front: the --set that gave it, or
// its file:line:column.
TEST(ConfigMessages, ACoreRefusalOfAnOptionIsLocatedAtItsKey) {
  compose::Config set =
      compose::Config::from_string("[simulation]\nt_final = 15.0\ndt = 0.001\n", "<file>", ".");
  EXPECT_EQ(simulation_refusal(set), "(no exception)");  // Valid but for what is set below.
  set.apply_override("simulation.dt=-1");
  EXPECT_EQ(simulation_refusal(set),
            "--set simulation.dt=-1: simulation.dt: must be > 0 and finite, got -1; e.g. "
            "dt = 0.001");
  // t_final on line 3, column 11 of the file.
  const compose::Config file =
      compose::Config::from_string("[simulation]\ndt = 0.001\nt_final = 15.0005\n", "<file>", ".");
  EXPECT_EQ(simulation_refusal(file),
            "<file>:3:11: simulation.t_final: 15.0005 is not a whole number of steps dt = 0.001; "
            "make t_final a multiple of dt");
  // error_band on line 2, column 14.
  const compose::Config settling =
      compose::Config::from_string("[settling]\nerror_band = 1.5\n", "<file>", ".");
  MetricOptions metrics;
  SettleOptions settle;
  EXPECT_EQ(test::message_of(
                [&] { compose::read_settling(settling.top().table("settling"), metrics, settle); }),
            "<file>:2:14: settling.error_band: must lie in [0, 1), a fraction of the command, "
            "got 1.5; e.g. 0.02");
}

// An option the file leaves to its default but that a check refuses for the others' sake is
// named at the section's table, with the fix.
TEST(ConfigMessages, ARefusedDefaultIsNamedAtItsSection) {
  // 1e7 steps of a three-state plant need more than the default 1024 MiB.
  const compose::Config c = compose::Config::from_string(
      "# run\n[simulation]\nt_final = 100.0\ndt = 1e-5\n", "<file>", ".");
  const std::string what = simulation_refusal(c, 3);
  EXPECT_THAT(what, StartsWith("<file>:2:1: simulation.max_memory_mb: the run would need "));
  EXPECT_THAT(what, HasSubstr("more than max_memory_mb = 1024; set simulation.output_every ="));
}

TEST(ConfigMessages, CountsTakeTheirPlural) {
  EXPECT_EQ(plural(1, "entry"), "1 entry");
  EXPECT_EQ(plural(2, "entry"), "2 entries");
  EXPECT_EQ(plural(0, "key"), "0 keys");
  EXPECT_EQ(plural(3, "state"), "3 states");
}

}  // namespace config_messages_test
}  // namespace
}  // namespace smc
