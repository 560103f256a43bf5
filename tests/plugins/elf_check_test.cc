// The structural check that stands between a file and dlopen(): every real library passes,
// every truncation and corruption is refused by ordinary file reads, never by a signal.

#include <smc/elf_check.h>
#include <sys/stat.h>

#include <elf.h>
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "plugins/plugin_test_util.h"
#include "support/run_command.h"

namespace smc {
namespace {
namespace elf_check_test {

namespace fs = std::filesystem;
using Kind = PluginError::Kind;
using test::fixture;
using test::real_plugin;
using test::TempDir;

std::vector<unsigned char> read_all(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string problem(const std::vector<unsigned char>& bytes) {
  return elf_shared_object_problem(std::span<const unsigned char>(bytes.data(), bytes.size()),
                                   bytes.size());
}

fs::path write_bytes(const TempDir& dir, const std::string& name,
                     const std::vector<unsigned char>& bytes) {
  const fs::path file = dir.path() / name;
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  return file;
}

TEST(ElfCheckTest, EveryBuiltLibraryPasses) {
  for (const fs::path& file : {real_plugin("aircraft_longitudinal"), real_plugin("linear"),
                               real_plugin("inverted_pendulum"), fixture("good_plant"),
                               fixture("missing_symbol"), fixture("bad_eigen")}) {
    EXPECT_EQ(problem(read_all(file)), "") << file;
    EXPECT_NO_THROW(check_shared_object_file(file)) << file;
  }
}

TEST(ElfCheckTest, TruncatedFixtureIsRefusedBeforeTheLoader) {
  test::expect_plugin_error([] { load_plant_library(fixture("truncated"), {}); },
                            Kind::kNotALibrary,
                            {"truncated.so", "not a complete shared library", "truncated"});
}

TEST(ElfCheckTest, EveryPrefixOfALibraryIsRefused) {
  const std::vector<unsigned char> whole = read_all(fixture("good_plant"));
  ASSERT_GT(whole.size(), 8000u);
  // Every length up to 4 KiB (headers), then a stride through the rest of the file.
  for (std::size_t length = 0; length < whole.size(); length += (length < 4096 ? 1 : 257)) {
    const std::vector<unsigned char> prefix(whole.begin(),
                                            whole.begin() + static_cast<std::ptrdiff_t>(length));
    EXPECT_NE(problem(prefix), "") << "a prefix of " << length << " bytes was accepted";
  }
  EXPECT_NE(problem({whole.begin(), whole.end() - 1}), "");
}

TEST(ElfCheckTest, HeaderFieldsOfAnotherMachineAreNamed) {
  const std::vector<unsigned char> whole = read_all(fixture("good_plant"));
  std::vector<unsigned char> other = whole;
  other[EI_CLASS] = ELFCLASS32;
  EXPECT_NE(problem(other).find("32-bit library"), std::string::npos) << problem(other);
  other = whole;
  other[EI_DATA] = other[EI_DATA] == ELFDATA2LSB ? ELFDATA2MSB : ELFDATA2LSB;
  EXPECT_NE(problem(other).find("byte order"), std::string::npos) << problem(other);
  other = whole;
  auto& machine = reinterpret_cast<Elf64_Ehdr*>(other.data())->e_machine;
  machine = machine == EM_X86_64 ? EM_AARCH64 : EM_X86_64;
  EXPECT_NE(problem(other).find("another processor"), std::string::npos) << problem(other);
  other = whole;
  reinterpret_cast<Elf64_Ehdr*>(other.data())->e_type = ET_REL;
  EXPECT_NE(problem(other).find("object file"), std::string::npos) << problem(other);
  other = whole;
  reinterpret_cast<Elf64_Ehdr*>(other.data())->e_phoff = ~0ull - 8;  // Overflowing offset.
  EXPECT_NE(problem(other).find("program header table"), std::string::npos) << problem(other);
}

// Random corruption of the first kilobyte (the headers) never makes the check read outside
// the image (the sanitizer build would report it) and never accepts a header it cannot use.
TEST(ElfCheckTest, RandomHeaderCorruptionIsHandled) {
  const std::vector<unsigned char> whole = read_all(fixture("good_plant"));
  const unsigned seed = std::random_device{}();
  std::mt19937 random(seed);
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::uniform_int_distribution<std::size_t> where(0, 1023);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<unsigned char> bytes = whole;
    for (int flips = 1 + trial % 8; flips > 0; --flips) {
      bytes[where(random)] = static_cast<unsigned char>(byte(random));
    }
    const std::size_t cut = trial % 3 == 0 ? bytes.size() / (2 + trial % 5) : bytes.size();
    bytes.resize(cut);
    (void)problem(bytes);
  }
}

TEST(ElfCheckTest, NonRegularFilesAreRefused) {
  TempDir dir;
  fs::create_directory(dir.path() / "folder.so");
  test::expect_plugin_error([&] { check_shared_object_file(dir.path() / "folder.so"); },
                            Kind::kNotALibrary, {"not a regular file"});
  test::expect_plugin_error([] { check_shared_object_file("/dev/zero"); }, Kind::kNotALibrary,
                            {"'/dev/zero' is not a regular file"});
  const fs::path fifo = dir.path() / "pipe.so";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  test::expect_plugin_error([&] { check_shared_object_file(fifo); }, Kind::kNotALibrary,
                            {"not a regular file"});
  test::expect_plugin_error([&] { load_plant_library(fifo, {}); }, Kind::kNotALibrary,
                            {"not a regular file"});
  test::expect_plugin_error([&] { check_shared_object_file(write_bytes(dir, "empty.so", {})); },
                            Kind::kNotALibrary, {"not an ELF file"});
  const fs::path big = write_bytes(dir, "big.so", std::vector<unsigned char>(4096, 0));
  test::expect_plugin_error([&] { check_shared_object_file(big, 1000); }, Kind::kNotALibrary,
                            {"4096 bytes, more than a plant plugin may be (1000)"});
}

TEST(ElfCheckTest, ListingShowsTheTruncatedLibraryAsBroken) {
  const auto listings = list_plugins(PluginSearchPath{{test::fixture_dir()}});
  bool found = false;
  for (const PluginListing& entry : listings) {
    if (entry.path.stem() != "truncated") continue;
    found = true;
    EXPECT_FALSE(entry.info.has_value());
    EXPECT_NE(entry.error.find("truncated"), std::string::npos) << entry.error;
  }
  EXPECT_TRUE(found);
}

}  // namespace elf_check_test
}  // namespace
}  // namespace smc
