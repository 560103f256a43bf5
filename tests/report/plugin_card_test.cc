// plugin_card.cc: `smc plugins NAME` (plugin_card.h) on the real plugins: the card lists every
// parameter the plant declares, and a configured plant's states, inputs, limits and operating
// point are the plant's own; `linear` (which needs A and B) is listed unconfigured.

#include <gtest/gtest.h>

#include <smc/base/error.h>
#include <smc/compose/design_config.h>
#include <smc/report/plugin_card.h>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "support/expect.h"
#include "support/real_plugins.h"

namespace smc {
namespace {
namespace report_plugin_card_test {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The plant `name` configured with its defaults, as a configuration loads it.
LoadedPlant load(const std::string& name) {
  const compose::Config c = compose::Config::from_string("[plant]\nplugin = \"" + name + "\"\n",
                                                         "<test>", std::filesystem::path("."));
  return compose::load_configured_plant(c, c.top().table("plant"), test::real_plugins());
}

nlohmann::json card_of(const std::string& name) {
  return nlohmann::json::parse(report::plugin_card_json(name, test::real_plugins()).dump());
}

// The card's parameter entry named `name`, or null.
nlohmann::json parameter(const nlohmann::json& card, const std::string& name) {
  for (const nlohmann::json& p : card["parameters"]) {
    if (p["name"] == name) return p;
  }
  return nullptr;
}

void expect_lists_every_parameter(const nlohmann::json& card,
                                  const std::vector<ParameterSpec>& specs) {
  ASSERT_EQ(card["parameters"].size(), specs.size());
  for (const ParameterSpec& spec : specs) {
    const nlohmann::json p = parameter(card, spec.name);
    ASSERT_FALSE(p.is_null()) << spec.name;
    EXPECT_EQ(p["unit"], spec.unit) << spec.name;
    EXPECT_EQ(p["description"], spec.description) << spec.name;
    EXPECT_EQ(p["default"].is_null(), !spec.default_value.has_value()) << spec.name;
    EXPECT_EQ(p["required"].get<bool>(), !spec.default_value && !spec.optional) << spec.name;
  }
}

TEST(ReportPluginCard, EveryConfigurablePlantsCardIsItsOwnDeclarations) {
  for (const std::string name : {"aircraft_longitudinal", "maglev", "flexible_joint"}) {
    SCOPED_TRACE(name);
    const LoadedPlant plant = load(name);
    const PlantInfo& info = plant.info;
    const nlohmann::json card = card_of(name);
    EXPECT_EQ(card["name"], info.name);
    EXPECT_EQ(card["version"], info.version);
    EXPECT_EQ(card["description"], info.description);
    EXPECT_EQ(card["path"], plant.path.string());
    EXPECT_TRUE(card["configured"].get<bool>());
    EXPECT_FALSE(card.contains("needs"));
    EXPECT_EQ(card["linear_model_is_jacobian"].get<bool>(), info.linear_model_is_jacobian);
    expect_lists_every_parameter(card, plant.plant->parameters());
    const OperatingPoint op = plant.plant->operating_point();
    ASSERT_EQ(card["states"].size(), info.state_names.size());
    for (std::size_t i = 0; i < info.state_names.size(); ++i) {
      const nlohmann::json& s = card["states"][i];
      EXPECT_EQ(s["name"], info.state_names[i]);
      EXPECT_EQ(s["unit"], info.state_units.empty() ? "" : info.state_units[i]);
      EXPECT_EQ(s["operating_point"].get<double>(), op.x(static_cast<Eigen::Index>(i)));
    }
    ASSERT_EQ(card["inputs"].size(), info.input_names.size());
    for (std::size_t j = 0; j < info.input_names.size(); ++j) {
      const nlohmann::json& u = card["inputs"][j];
      EXPECT_EQ(u["name"], info.input_names[j]);
      EXPECT_EQ(u["operating_point"].get<double>(), op.u(static_cast<Eigen::Index>(j)));
      // A finite limit is its value; none (±inf) is null.
      const double lo = info.input_min.empty() ? -INFINITY : info.input_min[j];
      const double hi = info.input_max.empty() ? INFINITY : info.input_max[j];
      if (std::isfinite(lo)) {
        EXPECT_EQ(u["min"].get<double>(), lo);
      } else {
        EXPECT_TRUE(u["min"].is_null());
      }
      if (std::isfinite(hi)) {
        EXPECT_EQ(u["max"].get<double>(), hi);
      } else {
        EXPECT_TRUE(u["max"].is_null());
      }
    }
  }
}

TEST(ReportPluginCard, TheMaglevCardSaysWhatItsSourceDocuments) {
  const nlohmann::json card = card_of("maglev");
  ASSERT_EQ(card["states"].size(), 2u);
  EXPECT_EQ(card["states"][0]["name"], "gap");
  EXPECT_EQ(card["states"][0]["unit"], "m");
  EXPECT_EQ(card["states"][0]["operating_point"].get<double>(), 0.008);
  EXPECT_EQ(card["states"][1]["name"], "velocity");
  EXPECT_EQ(card["states"][1]["unit"], "m/s");
  ASSERT_EQ(card["inputs"].size(), 1u);
  EXPECT_EQ(card["inputs"][0]["name"], "current");
  EXPECT_EQ(card["inputs"][0]["unit"], "A");
  EXPECT_EQ(card["inputs"][0]["min"].get<double>(), 0.0);
  EXPECT_EQ(card["inputs"][0]["max"].get<double>(), 3.0);
  // i* = gap sqrt(mass g / k) = 1.1426 A at 8 mm.
  EXPECT_NEAR(card["inputs"][0]["operating_point"].get<double>(),
              0.008 * std::sqrt(0.068 * 9.81 / 3.27e-5), 1e-12);
  EXPECT_TRUE(card["linear_model_is_jacobian"].get<bool>());
  for (const char* name : {"mass", "k", "g", "damping", "current_max", "gap_min", "gap_op"}) {
    EXPECT_FALSE(parameter(card, name).is_null()) << name;
  }
  EXPECT_EQ(parameter(card, "mass")["default"].get<double>(), 0.068);
  EXPECT_EQ(parameter(card, "mass")["unit"], "kg");
}

TEST(ReportPluginCard, APlantThatNeedsParametersIsListedUnconfigured) {
  const nlohmann::json card = card_of("linear");
  EXPECT_FALSE(card["configured"].get<bool>());
  ASSERT_TRUE(card.contains("needs"));
  const std::string needs = card["needs"].get<std::string>();
  EXPECT_TRUE(contains(needs, "A") || contains(needs, "B")) << needs;
  EXPECT_EQ(card["name"], "linear");
  const std::filesystem::path library = resolve_plugin("linear", test::real_plugins());
  EXPECT_EQ(card["path"], std::filesystem::canonical(library).string());
  // Its parameters are still listed, A and B required.
  expect_lists_every_parameter(card, plugin_parameters(library));
  for (const char* name : {"A", "B"}) {
    const nlohmann::json p = parameter(card, name);
    ASSERT_FALSE(p.is_null()) << name;
    EXPECT_TRUE(p["required"].get<bool>()) << name;
  }
  EXPECT_FALSE(card.contains("states"));
}

TEST(ReportPluginCard, ALibraryPathWorksAsAName) {
  const std::filesystem::path library = resolve_plugin("maglev", test::real_plugins());
  const nlohmann::json by_path = report::plugin_card_json(library.string(), PluginSearchPath{});
  EXPECT_EQ(by_path, report::plugin_card_json("maglev", test::real_plugins()));
}

TEST(ReportPluginCard, AMissingPluginIsAPluginError) {
  EXPECT_THROW((void)report::plugin_card_json("no_such_plant", test::real_plugins()), PluginError);
  const std::string message = test::message_of(
      [] { (void)report::plugin_card_json("no_such_plant", test::real_plugins()); });
  EXPECT_TRUE(contains(message, "no_such_plant")) << message;
}

TEST(ReportPluginCard, TheTextShowsEveryEntryOfTheCard) {
  for (const std::string name : {"maglev", "linear"}) {
    const nlohmann::json card = card_of(name);
    std::ostringstream out;
    report::print_plugin_card(out, card);
    const std::string text = out.str();
    EXPECT_EQ(text.rfind(name, 0), 0u) << text;
    EXPECT_TRUE(contains(text, card["path"].get<std::string>())) << text;
    for (const nlohmann::json& p : card["parameters"]) {
      EXPECT_TRUE(contains(text, p["name"].get<std::string>())) << p["name"] << " in " << text;
    }
    if (card["configured"].get<bool>()) {
      for (const nlohmann::json& s : card["states"]) {
        EXPECT_TRUE(contains(text, s["name"].get<std::string>())) << text;
      }
      for (const nlohmann::json& u : card["inputs"]) {
        EXPECT_TRUE(contains(text, u["name"].get<std::string>())) << text;
      }
    }
  }
}

}  // namespace report_plugin_card_test
}  // namespace
}  // namespace smc
