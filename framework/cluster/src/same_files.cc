#include <smc/cluster/same_files.h>

#include <smc/base/hash.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace smc::cluster {

namespace fs = std::filesystem;

FileStamp file_stamp(const fs::path& path) {
  fs::path seen = path;
  if (const char* root = std::getenv("SMC_TEST_FILE_ROOT"))
    seen = fs::path(root) / path.relative_path();
  FileStamp s;
  std::ifstream in(seen, std::ios::binary);
  std::error_code ec;
  if (!in || !fs::is_regular_file(seen, ec)) return s;
  s.present = true;
  ByteHash hash;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    const std::streamsize n = in.gcount();
    hash.add(buffer, static_cast<std::size_t>(n));
    s.size += static_cast<std::uintmax_t>(n);
    if (!in) break;
  }
  s.hash = hash.value();
  return s;
}

void check_same_files(const Session& session, const std::vector<fs::path>& files) {
  std::string list;
  for (const fs::path& f : files) list += f.string() + "\n";
  list = session.broadcast(list);
  std::vector<fs::path> paths;
  for (std::size_t at = 0; at < list.size();) {
    const std::size_t end = list.find('\n', at);
    paths.emplace_back(list.substr(at, end - at));
    at = end + 1;
  }
  std::ostringstream mine;
  for (const fs::path& p : paths) {
    const FileStamp s = file_stamp(p);
    mine << s.present << " " << s.size << " " << s.hash << "\n";
  }
  const std::vector<std::string> stamps = session.gather(mine.str());
  std::string problems;
  if (session.leader()) {
    const std::vector<std::string> hosts = session.gather(session.host());
    std::vector<FileStamp> reference(paths.size());
    for (std::size_t r = 0; r < stamps.size(); ++r) {
      std::istringstream in(stamps[r]);
      for (std::size_t k = 0; k < paths.size(); ++k) {
        FileStamp s;
        in >> s.present >> s.size >> s.hash;
        const std::string where =
            "rank " + std::to_string(r) + " (" + hosts[r] + "): '" + paths[k].string() + "'";
        if (r == 0) {
          reference[k] = s;
          if (!s.present) problems += where + " is missing on rank 0 itself\n";
        } else if (!s.present) {
          problems += where +
                      " is missing; every rank loads the plugin from the path rank 0 "
                      "resolved: install the same build at that path on every node, or put "
                      "it on a shared file system\n";
        } else if (s.size != reference[k].size || s.hash != reference[k].hash) {
          problems += where + " differs from rank 0's (" + std::to_string(s.size) +
                      " bytes, hash " + std::to_string(s.hash) + ", against " +
                      std::to_string(reference[k].size) + " bytes, hash " +
                      std::to_string(reference[k].hash) +
                      "): install the same build on every node\n";
        }
      }
    }
  } else {
    (void)session.gather(session.host());
  }
  if (!problems.empty()) problems.pop_back();
  const std::string verdict = session.broadcast(problems);
  if (verdict.empty()) return;
  if (session.leader()) throw Error("the plugin is not the same on every rank:\n" + verdict);
  throw FollowerExit("stopped by rank 0");
}

}  // namespace smc::cluster
