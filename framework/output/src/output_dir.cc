#include <smc/output/output_dir.h>

#include <smc/base/error.h>
#include <unistd.h>
#include <algorithm>
#include <random>
#include <string>

namespace smc::output {

namespace {

// The folder `dir` names, absolute, without a trailing separator ("run/" is "run").
std::filesystem::path folder_of(const std::filesystem::path& dir) {
  std::filesystem::path target = std::filesystem::absolute(dir).lexically_normal();
  if (target.filename().empty() && target.has_parent_path()) target = target.parent_path();
  return target;
}

}  // namespace

void check_output_dir(const std::filesystem::path& dir, bool force) {
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) return;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw Error("the output folder '" + dir.string() +
                "' exists and is not a folder; choose another path");
  }
  // Replacing it would delete the working folder with it.
  const std::filesystem::path here =
      std::filesystem::weakly_canonical(std::filesystem::current_path(ec), ec);
  const std::filesystem::path target = std::filesystem::weakly_canonical(folder_of(dir), ec);
  if (!ec &&
      std::mismatch(target.begin(), target.end(), here.begin(), here.end()).first == target.end()) {
    throw Error("the output folder '" + dir.string() +
                "' is the working folder or holds it, and replacing it would delete it; "
                "choose a folder of its own");
  }
  if (!std::filesystem::is_empty(dir, ec) && !force) {
    throw Error("the output folder '" + dir.string() +
                "' is not empty; give --force to replace it, or choose another folder");
  }
}

std::filesystem::path make_stage(const std::filesystem::path& dir) {
  const std::filesystem::path target = folder_of(dir);
  const std::filesystem::path parent = target.parent_path();
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) throw Error("cannot create '" + parent.string() + "': " + ec.message());
  std::random_device random;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::filesystem::path stage =
        parent / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                  std::to_string(random() % 1000000));
    if (std::filesystem::create_directory(stage, ec)) return stage;
  }
  throw Error("cannot create a staging folder in '" + parent.string() + "': " + ec.message());
}

void commit_stage(const std::filesystem::path& stage, const std::filesystem::path& dir) {
  std::error_code ec;
  const std::filesystem::path target = folder_of(dir);
  if (std::filesystem::exists(target, ec)) {
    // Move the old folder aside first so that a failure leaves it intact.
    const std::filesystem::path old = stage.string() + ".old";
    std::filesystem::rename(target, old, ec);
    if (ec) {
      std::filesystem::remove_all(stage, ec);
      throw Error("cannot replace '" + target.string() + "': " + ec.message());
    }
    std::filesystem::rename(stage, target, ec);
    if (ec) {
      std::error_code ignored;
      std::filesystem::rename(old, target, ignored);
      std::filesystem::remove_all(stage, ignored);
      throw Error("cannot move the results into '" + target.string() + "': " + ec.message());
    }
    std::filesystem::remove_all(old, ec);
    return;
  }
  std::filesystem::rename(stage, target, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove_all(stage, ignored);
    throw Error("cannot move the results into '" + target.string() + "': " + ec.message());
  }
}

void write_staged(const std::filesystem::path& dir,
                  const std::function<void(const std::filesystem::path& stage)>& fill) {
  const std::filesystem::path stage = make_stage(dir);
  try {
    fill(stage);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(stage, ec);
    throw;
  }
  commit_stage(stage, dir);
}

}  // namespace smc::output
