#pragma once
/// @file same_files.h
/// Before a distributed study starts: the plugins rank 0 resolved are present, and the same
/// bytes, on every rank.

#include <smc/cluster/session.h>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace smc::cluster {

/// What one rank sees of a file.
struct FileStamp {
  bool present = false;
  std::uintmax_t size = 0;
  std::uint64_t hash = 0;  ///< FNV-1a 64 of the bytes.
};

/// The stamp of `path` as this process sees it. For tests only, SMC_TEST_FILE_ROOT=DIR makes
/// a rank look at DIR/path instead: a node whose file system differs, on one machine.
FileStamp file_stamp(const std::filesystem::path& path);

/// Collective: rank 0's `files` (the plugin libraries the study loads, by absolute path) are
/// stamped on every rank and compared with rank 0's.
/// @throws Error on rank 0 naming every rank (and host) where a file is missing or differs
///         in size or hash, and the fix; FollowerExit on the others.
void check_same_files(const Session& session, const std::vector<std::filesystem::path>& files);

}  // namespace smc::cluster
