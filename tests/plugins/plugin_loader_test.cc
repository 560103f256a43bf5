#include <smc/plugin_loader.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>

#include <smc/base/error.h>
#include <smc/plugin_api.h>

#include "plugins/plugin_test_util.h"
#include "support/run_command.h"

namespace smc {
namespace {
namespace plugin_loader_test {

namespace fs = std::filesystem;
using test::TempDir;
using Kind = PluginError::Kind;
using test::expect_invalid_argument;
using test::expect_plugin_error;
using test::fixture;
using test::fixture_dir;
using test::library_loaded;
using test::real_plugin;
using test::real_plugin_dir;
using test::shadow_dir;

LoadedPlant load_fixture(const std::string& name, const ParameterSet& params = {}) {
  return load_plant_library(fixture(name), params);
}

// --- Resolution --------------------------------------------------------------------------------

TEST(PluginLoaderTest, ResolvesNameInSearchFolders) {
  const PluginSearchPath path{{"/nonexistent/smc", fixture_dir()}};
  EXPECT_EQ(resolve_plugin("good_plant", path), fixture_dir() / "good_plant.so");
}

TEST(PluginLoaderTest, NotFoundListsFoldersAvailableNamesAndFix) {
  const PluginSearchPath path{{"/nonexistent/smc", fixture_dir(), real_plugin_dir()}};
  const std::string message = expect_plugin_error(
      [&] { resolve_plugin("good_plnt", path); }, Kind::kNotFound,
      {"no plant named 'good_plnt'", "/nonexistent/smc (missing)", fixture_dir().string(),
       real_plugin_dir().string(), "good_plant", "aircraft_longitudinal", "linear",
       "did you mean 'good_plant'", "set SMC_PLUGIN_PATH or give a path to the .so"});
  EXPECT_EQ(message.find(fixture_dir().string() + " (missing)"), std::string::npos);
}

TEST(PluginLoaderTest, NotFoundWithNoFoldersSaysSo) {
  expect_plugin_error([] { resolve_plugin("anything", PluginSearchPath{}); }, Kind::kNotFound,
                      {"[] (no folders)", "available: (none)", "SMC_PLUGIN_PATH"});
}

TEST(PluginLoaderTest, ExplicitPathIsUsedAsIs) {
  const PluginSearchPath nothing;
  EXPECT_EQ(resolve_plugin(fixture("good_plant").string(), nothing), fixture("good_plant"));
  expect_plugin_error([&] { resolve_plugin("/nonexistent/smc/x.so", nothing); }, Kind::kNotFound,
                      {"no plugin file '/nonexistent/smc/x.so'"});
}

TEST(PluginLoaderTest, NameIsNeverFoundViaWorkingDirectory) {
  TempDir empty;
  test::ScopedCwd cwd(fixture_dir());
  test::ScopedEnv env("SMC_PLUGIN_PATH", std::nullopt);
  expect_plugin_error([&] { resolve_plugin("good_plant", PluginSearchPath{{empty.path()}}); },
                      Kind::kNotFound, {"no plant named 'good_plant'"});
  expect_plugin_error([&] { resolve_plugin("good_plant", PluginSearchPath::from_environment()); },
                      Kind::kNotFound, {"no plant named 'good_plant'"});
  // An explicit relative path is the user's choice and does work.
  EXPECT_EQ(resolve_plugin("./good_plant.so", PluginSearchPath{}), fs::path("./good_plant.so"));
  EXPECT_EQ(load_plant("good_plant.so", {}, PluginSearchPath{}).path, fixture("good_plant"));
}

TEST(PluginLoaderTest, EnvironmentOrderIsPluginPathThenExeFolderThenInstalled) {
  test::ScopedEnv env("SMC_PLUGIN_PATH",
                      shadow_dir().string() + "::" + fixture_dir().string() + ":");
  const PluginSearchPath path = PluginSearchPath::from_environment();
  ASSERT_GE(path.folders.size(), 3u);
  EXPECT_EQ(path.folders[0], shadow_dir());
  EXPECT_EQ(path.folders[1], fixture_dir());
  // bin/smc_plugin_tests → bin/../lib/smc/plugins, the real build-tree plugin folder.
  EXPECT_EQ(fs::weakly_canonical(path.folders[2]), fs::weakly_canonical(real_plugin_dir()));
  // Empty entries (which would mean the working directory) are dropped.
  for (const auto& folder : path.folders) {
    EXPECT_FALSE(folder.empty());
    EXPECT_NE(fs::weakly_canonical(folder), fs::current_path());
  }
}

TEST(PluginLoaderTest, PluginPathComesBeforeExeFolder) {
  {
    test::ScopedEnv env("SMC_PLUGIN_PATH", shadow_dir().string());
    const LoadedPlant shadow = load_plant("linear", {});
    EXPECT_EQ(shadow.path, fs::canonical(shadow_dir() / "linear.so"));
    EXPECT_EQ(shadow.info.version, "0.0.0-shadow");
  }
  {
    test::ScopedEnv env("SMC_PLUGIN_PATH", std::nullopt);
    EXPECT_EQ(resolve_plugin("linear", PluginSearchPath::from_environment()).lexically_normal(),
              real_plugin("linear").lexically_normal());
  }
}

// --- Failure kinds -----------------------------------------------------------------------------

TEST(PluginLoaderTest, MissingFileIsNotFound) {
  expect_plugin_error([] { load_plant_library("/nonexistent/smc/gone.so", {}); }, Kind::kNotFound,
                      {"'/nonexistent/smc/gone.so'"});
}

TEST(PluginLoaderTest, NonElfFileIsRefusedBeforeTheLoader) {
  TempDir dir;
  const fs::path file = dir.path() / "garbage.so";
  std::ofstream(file) << std::string(256, '#') << "\nthis is not an ELF file\n";
  expect_plugin_error([&] { load_plant_library(file, {}); }, Kind::kNotALibrary,
                      {file.string(), "not an ELF file"});
}

TEST(PluginLoaderTest, MissingAbiSymbolIsNotAPlugin) {
  expect_plugin_error([] { load_fixture("missing_symbol"); }, Kind::kNotAPlugin,
                      {"'missing_symbol.so' exports no smc plant (missing symbol smc_plugin_abi); "
                       "was it built with smc_add_plant_plugin?"});
}

TEST(PluginLoaderTest, MissingFactoryIsNotAPlugin) {
  expect_plugin_error([] { load_fixture("no_factory"); }, Kind::kNotAPlugin,
                      {"'no_factory.so'", "missing symbol smc_create_plant"});
}

TEST(PluginLoaderTest, AbiVersionMismatchNamesBothVersions) {
  expect_plugin_error(
      [] { load_fixture("bad_abi_version"); }, Kind::kAbiMismatch,
      {"'bad_abi_version.so'", "ABI version 999",
       "this program uses ABI version " + std::to_string(plugin::kAbiVersion), "rebuild"});
}

TEST(PluginLoaderTest, EigenMismatchNamesFieldAndBothValues) {
  constexpr plugin::AbiRecord host = plugin::current_abi_record();
  const std::string ours = std::to_string(host.eigen_world) + "." +
                           std::to_string(host.eigen_major) + "." +
                           std::to_string(host.eigen_minor);
  const std::string theirs = std::to_string(host.eigen_world) + "." +
                             std::to_string(host.eigen_major) + "." +
                             std::to_string(host.eigen_minor + 1);
  expect_plugin_error([] { load_fixture("bad_eigen"); }, Kind::kAbiMismatch,
                      {"'bad_eigen.so'",
                       "EIGEN_MINOR_VERSION is " + std::to_string(host.eigen_minor + 1) +
                           " in the plugin but " + std::to_string(host.eigen_minor) + " here",
                       "plugin built with Eigen " + theirs, "this program with Eigen " + ours});
}

TEST(PluginLoaderTest, ThrowingFactoryMessageOutlivesTheLibrary) {
  std::string message;
  try {
    load_fixture("throwing_factory");
    FAIL() << "no exception";
  } catch (const PluginError& e) {
    EXPECT_EQ(e.kind(), Kind::kFactoryThrew);
    // The plugin is unloaded by now; the message must be the host's own copy.
    EXPECT_FALSE(library_loaded(fixture("throwing_factory")));
    message = e.what();
  }
  EXPECT_NE(message.find("the factory of 'throwing_factory.so' threw: "
                         "throwing_factory: calibration table missing"),
            std::string::npos)
      << message;
}

TEST(PluginLoaderTest, NonFiniteModelIsNonFinite) {
  expect_plugin_error([] { load_fixture("nan_model"); }, Kind::kNonFinite,
                      {"plant 'nan_model'", "A(0, 1) = nan"});
}

TEST(PluginLoaderTest, ModelDimensionsDifferentFromNamesAreBadMetadata) {
  expect_plugin_error([] { load_fixture("wrong_dims"); }, Kind::kBadMetadata,
                      {"plant 'wrong_dims'", "declares 2 states and 1 input,", "A 3x3"});
}

TEST(PluginLoaderTest, DuplicateStateNamesAreBadMetadata) {
  expect_plugin_error([] { load_fixture("duplicate_names"); }, Kind::kBadMetadata,
                      {"'duplicate_names.so'", "state name 'x' appears twice"});
}

TEST(PluginLoaderTest, NameDifferentFromFileStemIsBadMetadata) {
  expect_plugin_error([] { load_fixture("wrong_name"); }, Kind::kBadMetadata,
                      {"calls itself 'someone_else'", "file stem 'wrong_name'"});
}

TEST(PluginLoaderTest, NoStatesAfterConfigurationIsBadMetadata) {
  expect_plugin_error([] { load_fixture("no_states"); }, Kind::kBadMetadata,
                      {"plant 'no_states'", "after configuration", "no states"});
}

TEST(PluginLoaderTest, InconsistentParameterSpecIsBadMetadata) {
  expect_plugin_error([] { load_fixture("bad_param_spec"); }, Kind::kBadMetadata,
                      {"parameter 'K' as a matrix but its default is a scalar"});
}

TEST(PluginLoaderTest, UserParameterMistakesAreInvalidArgument) {
  ParameterSet misspelt;
  misspelt.set("gian", 2.0);
  expect_invalid_argument([&] { load_fixture("good_plant", misspelt); },
                          {"'gian'", "did you mean 'gain'"});
  ParameterSet mistyped;
  mistyped.set("gain", Eigen::VectorXd(Eigen::VectorXd::Ones(2)));
  expect_invalid_argument([&] { load_fixture("good_plant", mistyped); },
                          {"'gain'", "must be a scalar, got a list of 2 numbers"});
}

// --- Success and lifetime ----------------------------------------------------------------------

TEST(PluginLoaderTest, LoadsGoodPlantWithParameters) {
  ParameterSet params;
  params.set("gain", 2.0);
  const LoadedPlant loaded = load_fixture("good_plant", params);
  EXPECT_EQ(loaded.path, fs::canonical(fixture("good_plant")));
  EXPECT_EQ(loaded.info.name, "good_plant");
  EXPECT_EQ(loaded.info.version, "0.1.0");
  ASSERT_TRUE(loaded.plant->configured());
  const LinearModel model = loaded.plant->linear_model();
  EXPECT_EQ(model.B(1, 0), 2.0);
  Eigen::VectorXd dx(2);
  loaded.plant->derivatives(0.0, Eigen::Vector2d(1.0, 0.5), Eigen::VectorXd::Constant(1, 1.0), dx);
  EXPECT_EQ(dx, Eigen::Vector2d(0.5, -2.0 - 1.5 + 2.0));
}

TEST(PluginLoaderTest, PlantKeepsItsLibraryLoaded) {
  const fs::path library = fixture("good_plant");
  ASSERT_FALSE(library_loaded(library)) << "another test leaked a handle";
  std::shared_ptr<Plant> plant;
  {
    LoadedPlant loaded = load_plant("good_plant", {}, PluginSearchPath{{fixture_dir()}});
    plant = loaded.plant;
  }  // Every other handle is gone; only the plant remains.
  ASSERT_TRUE(library_loaded(library));
  Eigen::VectorXd dx(2);
  plant->derivatives(0.0, Eigen::Vector2d(1.0, 0.0), Eigen::VectorXd::Zero(1), dx);
  EXPECT_EQ(dx, Eigen::Vector2d(0.0, -2.0));
  EXPECT_EQ(plant->info().name, "good_plant");

  std::weak_ptr<Plant> watcher = plant;
  plant.reset();
  EXPECT_TRUE(watcher.expired());
  // The deleter lets go of the library with the plant, weak_ptrs notwithstanding.
  EXPECT_FALSE(library_loaded(library));
}

TEST(PluginLoaderTest, FailedLoadsUnloadTheLibrary) {
  for (const char* name : {"nan_model", "wrong_dims", "bad_abi_version"}) {
    EXPECT_ANY_THROW(load_fixture(name));
    EXPECT_FALSE(library_loaded(fixture(name))) << name;
  }
}

// --- Listing -----------------------------------------------------------------------------------

const PluginListing* find_listing(const std::vector<PluginListing>& listings,
                                  const std::string& stem) {
  auto it = std::find_if(listings.begin(), listings.end(),
                         [&](const PluginListing& l) { return l.path.stem() == stem; });
  return it == listings.end() ? nullptr : &*it;
}

TEST(PluginLoaderTest, ListsRealPlantsWithVersionsAndDimensions) {
  const auto listings = list_plugins(PluginSearchPath{{"/nonexistent/smc", real_plugin_dir()}});
  const PluginListing* aircraft = find_listing(listings, "aircraft_longitudinal");
  ASSERT_NE(aircraft, nullptr);
  EXPECT_TRUE(aircraft->error.empty()) << aircraft->error;
  ASSERT_TRUE(aircraft->info.has_value());
  EXPECT_EQ(aircraft->version, "1.0.0");
  EXPECT_EQ(aircraft->states, 8);
  EXPECT_EQ(aircraft->inputs, 2);
  EXPECT_EQ(aircraft->path, fs::canonical(real_plugin("aircraft_longitudinal")));

  const PluginListing* linear = find_listing(listings, "linear");
  ASSERT_NE(linear, nullptr);
  EXPECT_TRUE(linear->error.empty()) << linear->error;
  ASSERT_TRUE(linear->info.has_value());
  EXPECT_EQ(linear->version, "1.0.0");
  EXPECT_EQ(linear->states, -1);  // Dimensions come from the required A and B.
  EXPECT_EQ(linear->inputs, -1);
}

TEST(PluginLoaderTest, ListsBrokenFixturesWithTheirErrors) {
  const auto listings = list_plugins(PluginSearchPath{{fixture_dir()}});
  const std::pair<const char*, const char*> broken[] = {
      {"bad_abi_version", "ABI version 999"},
      {"bad_eigen", "EIGEN_MINOR_VERSION"},
      {"missing_symbol", "missing symbol smc_plugin_abi"},
      {"no_factory", "missing symbol smc_create_plant"},
      {"throwing_factory", "calibration table missing"},
      {"duplicate_names", "appears twice"},
      {"wrong_name", "someone_else"},
  };
  for (const auto& [stem, part] : broken) {
    const PluginListing* entry = find_listing(listings, stem);
    ASSERT_NE(entry, nullptr) << stem;
    EXPECT_FALSE(entry->info.has_value()) << stem;
    EXPECT_NE(entry->error.find(part), std::string::npos) << stem << ": " << entry->error;
  }
  // Unconfigured metadata is fine for these; their faults show only when loaded.
  for (const char* stem : {"good_plant", "nan_model", "wrong_dims"}) {
    const PluginListing* entry = find_listing(listings, stem);
    ASSERT_NE(entry, nullptr) << stem;
    EXPECT_TRUE(entry->error.empty()) << stem << ": " << entry->error;
    EXPECT_EQ(entry->version, "0.1.0");
    EXPECT_EQ(entry->states, 2);
    EXPECT_EQ(entry->inputs, 1);
  }
  for (const auto& entry : listings) {
    EXPECT_FALSE(library_loaded(entry.path)) << entry.path;
  }
}

TEST(PluginLoaderTest, ListingFirstOccurrenceOfANameWins) {
  const auto listings = list_plugins(PluginSearchPath{{shadow_dir(), real_plugin_dir()}});
  const auto count = std::count_if(listings.begin(), listings.end(), [](const PluginListing& l) {
    return l.path.stem() == "linear";
  });
  EXPECT_EQ(count, 1);
  const PluginListing* linear = find_listing(listings, "linear");
  ASSERT_NE(linear, nullptr);
  EXPECT_EQ(linear->version, "0.0.0-shadow");
}

// load_plant_shared() reads and checks a library once per process: a same-size garbage file
// with the old modification time still gives plants (from the loaded library), which
// load_plant_library() refuses; a changed size is read again and refused.
TEST(PluginLoaderTest, ASharedLoadReadsTheLibraryOnceAndConfiguresEachPlant) {
  TempDir dir;
  const fs::path copy = dir.path() / "aircraft_longitudinal.so";
  std::filesystem::copy_file(real_plugin_dir() / "aircraft_longitudinal.so", copy);
  ParameterSet weak;
  weak.set("dB_LO", -0.25);
  const LoadedPlant first = load_plant_shared(copy, {});
  const LoadedPlant second = load_plant_shared(copy, weak);
  EXPECT_EQ(second.path, first.path);
  EXPECT_EQ(std::get<double>(second.plant->parameter_values().at("dB_LO")), -0.25);
  EXPECT_EQ(std::get<double>(first.plant->parameter_values().at("dB_LO")), 0.0);
  // Each plant its own: the truth differs, the nominal model does not.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(8), u = Eigen::VectorXd::Zero(2), d1(8), d2(8);
  x(6) = 1.0;  // The throttle: u' = X_dTH (1 + dB_LO) dTH.
  first.plant->derivatives(0.0, x, u, d1);
  second.plant->derivatives(0.0, x, u, d2);
  EXPECT_EQ(d2(0), 0.75 * d1(0));
  EXPECT_NE(d1(0), 0.0);
  EXPECT_EQ(second.make_instance()->parameter_values().at("dB_LO"),
            second.plant->parameter_values().at("dB_LO"));
  // A refused value is refused as load_plant_library() refuses it.
  ParameterSet bad;
  bad.set("dB_LO", -2.0);
  EXPECT_THROW((void)load_plant_shared(copy, bad), PluginError);
  // Garbage of the same size and time: still served from the loaded library.
  const auto when = std::filesystem::last_write_time(copy);
  const auto size = std::filesystem::file_size(copy);
  std::filesystem::remove(copy);
  {
    std::ofstream garbage(copy, std::ios::binary);
    garbage << std::string(size, 'x');
  }
  std::filesystem::last_write_time(copy, when);
  EXPECT_NO_THROW((void)load_plant_shared(copy, weak));
  EXPECT_THROW((void)load_plant_library(copy, weak), PluginError);
  // Another size: read again, and refused.
  {
    std::ofstream more(copy, std::ios::binary | std::ios::app);
    more << "x";
  }
  EXPECT_THROW((void)load_plant_shared(copy, weak), PluginError);
}

}  // namespace plugin_loader_test
}  // namespace
}  // namespace smc
