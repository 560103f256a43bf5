#include <smc/report/new_plant.h>

#include <report/plant_template.h>
#include <smc/base/error.h>
#include <cctype>
#include <fstream>

#include <smc/output/atomic_write.h>
#include <smc/output/output_dir.h>

namespace smc::report {

using namespace smc::compose;
using namespace smc::output;

namespace {

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
    text.replace(at, from.size(), to);
    at += to.size();
  }
}

std::string camel(const std::string& name) {
  std::string out;
  bool upper = true;
  for (char c : name) {
    if (c == '_') {
      upper = true;
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    upper = false;
  }
  return out;
}

std::string upper(const std::string& name) {
  std::string out;
  for (char c : name) out += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::vector<std::string> new_plant(const std::string& name, const std::filesystem::path& dir,
                                   bool force) {
  bool valid = !name.empty() && std::islower(static_cast<unsigned char>(name.front()));
  for (char c : name) {
    valid = valid && (std::islower(static_cast<unsigned char>(c)) ||
                      std::isdigit(static_cast<unsigned char>(c)) || c == '_');
  }
  if (!valid) {
    throw Error("plant name '" + name +
                "' must be a lower-case identifier ([a-z][a-z0-9_]*), e.g. quad_tank: it names "
                "the library, the plant and the C++ class");
  }
  const std::filesystem::path target = dir.empty() ? std::filesystem::path(name) : dir;
  check_output_dir(target, force);
  std::vector<std::string> written;
  write_staged(target, [&](const std::filesystem::path& stage) {
    for (const auto& [relative, content] : generated::plant_template()) {
      std::string path = relative;
      std::string text = content;
      replace_all(path, "mass_spring_damper", name);
      replace_all(text, "mass_spring_damper", name);
      replace_all(text, "MassSpringDamper", camel(name));
      replace_all(text, "MASS_SPRING_DAMPER", upper(name));
      const std::filesystem::path file = stage / path;
      std::filesystem::create_directories(file.parent_path());
      atomic_write(file, text);
      written.push_back(path);
    }
  });
  return written;
}

}  // namespace smc::report
