#pragma once
/// @file output_dir.h
/// Output folders written whole or not at all: staged in a temporary folder beside the target
/// and renamed into place, so a reader never sees half a run.

#include <filesystem>
#include <functional>

namespace smc::output {

/// Checks that `dir` may be written: absent, or empty or `force`, and never the working folder
/// or one that holds it (replacing it would delete the working folder).
/// @throws Error naming the folder and the fix (--force, another folder) otherwise.
void check_output_dir(const std::filesystem::path& dir, bool force);

/// Creates a fresh staging folder beside `dir`.
/// @throws Error when the parent cannot be created or written.
std::filesystem::path make_stage(const std::filesystem::path& dir);

/// Creates a staging folder beside `dir`, lets `fill` write into it, and renames it into place;
/// if `fill` throws, the stage is removed, `dir` is untouched and the exception propagates.
void write_staged(const std::filesystem::path& dir,
                  const std::function<void(const std::filesystem::path& stage)>& fill);

/// Replaces `dir` by `stage` (removing an old `dir` first, which check_output_dir allowed).
/// @throws Error naming the paths on failure; the stage is removed.
void commit_stage(const std::filesystem::path& stage, const std::filesystem::path& dir);

}  // namespace smc::output
