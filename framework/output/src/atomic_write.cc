#include <smc/output/atomic_write.h>

#include <sys/stat.h>
#include <unistd.h>

#include <smc/base/error.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace smc::output {

void atomic_write(const std::filesystem::path& target, std::string_view content) {
  std::filesystem::path folder = target.parent_path();
  if (folder.empty()) folder = ".";
  if (!std::filesystem::is_directory(folder)) {
    throw Error("cannot write '" + target.string() + "': folder '" + folder.string() +
                "' does not exist; create it first");
  }
  std::string name = ".";  // built stepwise: GCC 12 warns falsely on a + chain here
  name.append(target.filename().string()).append(".XXXXXX");
  std::string temp = (folder / name).string();
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) {
    throw Error("cannot write in '" + folder.string() + "': " + std::strerror(errno));
  }
  const auto fail = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    std::remove(temp.c_str());
    throw Error("cannot write '" + target.string() + "' (" + what + "): " + reason);
  };
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) fail("fsync");
  ::fchmod(fd, 0644);
  if (::close(fd) != 0) {
    std::remove(temp.c_str());
    throw Error("cannot write '" + target.string() + "': " + std::strerror(errno));
  }
  if (std::rename(temp.c_str(), target.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temp.c_str());
    throw Error("cannot write '" + target.string() + "': " + reason);
  }
}

}  // namespace smc::output
