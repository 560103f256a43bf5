#include <smc/output/gnuplot.h>

#include <smc/output/atomic_write.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

namespace smc::output {

namespace {

bool plain(unsigned char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
         std::strchr(" ,.:;_+-=/()[]%<>|*", c) != nullptr;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

std::string gnuplot_string(std::string_view text, std::size_t max_bytes) {
  std::string_view shown = text;
  bool cut = false;
  if (shown.size() > max_bytes) {
    std::size_t end = max_bytes;
    // Do not split a UTF-8 sequence: back off over continuation bytes.
    while (end > 0 && (static_cast<unsigned char>(shown[end]) & 0xC0) == 0x80) --end;
    shown = shown.substr(0, end);
    cut = true;
  }
  std::string out = "\"";
  char escape[8];
  for (char ch : shown) {
    unsigned char c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7F) c = ' ';
    if (plain(c)) {
      out += static_cast<char>(c);
    } else {
      std::snprintf(escape, sizeof escape, "\\%03o", c);
      out += escape;
    }
  }
  if (cut) out += "...";
  return out + "\"";
}

std::size_t title_width(std::size_t pixels, double font_pt) {
  const double chars = static_cast<double>(pixels) * 88.0 / 640.0 * 9.0 / font_pt;
  return std::max<std::size_t>(20, static_cast<std::size_t>(chars));
}

std::string gnuplot_title(const std::vector<std::string_view>& parts, std::size_t width,
                          std::size_t max_lines, std::string_view joiner) {
  width = std::max<std::size_t>(width, 8);
  std::vector<std::string_view> kept;
  std::size_t together = 0;
  for (std::string_view part : parts) {
    if (part.empty()) continue;
    together += (kept.empty() ? 0 : joiner.size()) + part.size();
    kept.push_back(part);
  }
  if (!joiner.empty() && kept.size() > 1 && together <= width) {
    std::string line;
    for (std::string_view part : kept)
      line += std::string(line.empty() ? "" : joiner) + std::string(part);
    return gnuplot_string(line, line.size());
  }
  max_lines = std::max(max_lines, kept.size());
  // The largest end <= at that does not split a UTF-8 sequence of `text`.
  const auto boundary = [](std::string_view text, std::size_t at) {
    while (at > 0 && at < text.size() && (static_cast<unsigned char>(text[at]) & 0xC0) == 0x80) {
      --at;
    }
    return at;
  };
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    // Lines left for this part: the parts after it keep one each.
    const std::size_t budget = max_lines - lines.size() - (kept.size() - 1 - i);
    std::string_view rest = kept[i];
    for (std::size_t n = 1; !rest.empty(); ++n) {
      if (rest.size() <= width) {
        lines.emplace_back(rest);
        break;
      }
      if (n == budget) {  // The last line this part may have: cut it.
        std::string_view head = rest.substr(0, boundary(rest, width - 3));
        lines.push_back(std::string(head) + "...");
        break;
      }
      // The last space within the line's width (only the window is searched: linear time).
      std::size_t cut = rest.substr(0, width + 1).rfind(' ');
      if (cut == std::string_view::npos || cut == 0)
        cut = std::max<std::size_t>(1, boundary(rest, width));
      lines.emplace_back(rest.substr(0, cut));
      rest = rest.substr(cut);
      while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
    }
  }
  std::string out = "\"";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string line = gnuplot_string(lines[i], lines[i].size());
    out += (i ? "\\n" : "") + line.substr(1, line.size() - 2);
  }
  return out + "\"";
}

std::string gnuplot_canvas_title(const std::vector<std::string_view>& parts, std::size_t pixels,
                                 double font_pt, std::size_t max_lines) {
  const std::string title = gnuplot_title(parts, title_width(pixels, font_pt), max_lines);
  std::size_t lines = 1;
  for (std::size_t at = title.find("\\n"); at != std::string::npos;
       at = title.find("\\n", at + 2)) {
    ++lines;
  }
  return "set tmargin " + std::to_string(lines + 2) + "\nset label 1000 " + title +
         " at screen 0.5, screen 1 center front offset 0, -1\n";
}

std::filesystem::path find_gnuplot() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::stringstream folders(path);
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    if (folder.empty()) continue;
    const std::filesystem::path candidate = std::filesystem::path(folder) / "gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) {
      std::error_code ec;
      if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
    }
  }
  return {};
}

namespace {

// Starts gnuplot on `script` in `dir`, its output into `log`: the child's pid, or -1 with
// `message` saying why not.
pid_t spawn_gnuplot(const std::filesystem::path& gnuplot, const std::filesystem::path& dir,
                    const std::filesystem::path& script_path, const std::filesystem::path& log_path,
                    std::string& message) {
  // Everything the child needs is prepared here: after fork() it only calls
  // async-signal-safe functions.
  const std::string program = gnuplot.string();
  const std::string script = script_path.string();
  const std::string folder = dir.string();
  const std::string log = log_path.string();
  char* const argv[] = {const_cast<char*>(program.c_str()), const_cast<char*>(script.c_str()),
                        nullptr};
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null_in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (null_in < 0 || out < 0 || ::chdir(folder.c_str()) != 0) ::_exit(126);
    ::dup2(null_in, STDIN_FILENO);
    ::dup2(out, STDOUT_FILENO);
    ::dup2(out, STDERR_FILENO);
    ::execv(program.c_str(), argv);
    ::_exit(127);
  }
  if (pid < 0) message = std::string("cannot start gnuplot: ") + std::strerror(errno);
  return pid;
}

// Waits for the started processes (pid > 0) until `timeout`, then kills those still running
// and says so in their outcome. The wait status of each is in `status` (-1: none).
std::vector<int> await_gnuplots(std::vector<pid_t>& pids, std::vector<GnuplotOutcome>& outcomes,
                                std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::vector<int> status(pids.size(), -1);
  std::size_t running = 0;
  for (pid_t pid : pids) running += pid > 0 ? 1 : 0;
  while (running > 0) {
    for (std::size_t i = 0; i < pids.size(); ++i) {
      if (pids[i] <= 0) continue;
      int st = 0;
      const pid_t done = ::waitpid(pids[i], &st, WNOHANG);
      if (done == pids[i] || (done < 0 && errno != EINTR)) {
        status[i] = done == pids[i] ? st : -1;
        pids[i] = 0;
        --running;
      }
    }
    if (running == 0) break;
    if (std::chrono::steady_clock::now() > deadline) {
      for (std::size_t i = 0; i < pids.size(); ++i) {
        if (pids[i] <= 0) continue;
        ::kill(pids[i], SIGKILL);
        int st = 0;
        ::waitpid(pids[i], &st, 0);
        pids[i] = 0;
        outcomes[i].message = "gnuplot did not finish within " +
                              std::to_string(timeout.count() / 1000) + " s and was stopped";
      }
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status;
}

// What became of a finished gnuplot, from its wait `status`, what it `said` and whether it
// made its output.
void gnuplot_verdict(GnuplotOutcome& outcome, const std::filesystem::path& gnuplot, int status,
                     const std::string& said, bool made) {
  const bool exited = status >= 0 && WIFEXITED(status);
  const int code = exited ? WEXITSTATUS(status) : -1;
  if (exited && code == 0 && made) {
    outcome.ok = true;
    outcome.message = said;  // Warnings, if any.
    return;
  }
  if (exited && code == 127) {
    outcome.message = "cannot run '" + gnuplot.string() + "'";
  } else if (!said.empty()) {
    outcome.message = said;
  } else if (!exited) {
    outcome.message = "gnuplot was killed by a signal";
  } else {
    outcome.message =
        "gnuplot exited with status " + std::to_string(code) + (made ? "" : " and drew nothing");
  }
}

}  // namespace

std::vector<GnuplotOutcome> run_gnuplot(const std::filesystem::path& gnuplot,
                                        const std::filesystem::path& dir,
                                        const std::vector<GnuplotJob>& jobs,
                                        std::chrono::milliseconds timeout) {
  std::vector<GnuplotOutcome> outcomes(jobs.size());
  std::vector<pid_t> pids(jobs.size(), -1);
  std::vector<std::filesystem::path> logs(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    logs[i] = dir / (".gnuplot-" + std::to_string(i) + ".log");
    pids[i] = spawn_gnuplot(gnuplot, dir, jobs[i].script, logs[i], outcomes[i].message);
  }
  const std::vector<int> status = await_gnuplots(pids, outcomes, timeout);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const std::string said = read_text(logs[i]);
    std::error_code ec;
    std::filesystem::remove(logs[i], ec);
    if (!outcomes[i].message.empty()) continue;  // Not started or stopped.
    const bool made = std::filesystem::exists(dir / jobs[i].output, ec);
    gnuplot_verdict(outcomes[i], gnuplot, status[i], said, made);
  }
  return outcomes;
}

std::vector<std::string> draw_figures(
    const std::filesystem::path& dir,
    const std::vector<std::pair<std::string, std::string>>& figures) {
  std::vector<std::string> notes;
  if (figures.empty()) return notes;
  const std::filesystem::path gnuplot = find_gnuplot();
  if (gnuplot.empty()) {
    notes.push_back("gnuplot is not on PATH: no figures were drawn (scripts/setup.sh installs it)");
    return notes;
  }
  std::vector<GnuplotJob> jobs;
  for (const auto& [file, script] : figures) {
    const std::filesystem::path path = dir / file;
    const std::filesystem::path gp = path.parent_path() / ("." + path.filename().string() + ".gp");
    atomic_write(gp, script);
    jobs.push_back({std::filesystem::relative(gp, dir), file});
  }
  const std::vector<GnuplotOutcome> drawn =
      run_gnuplot(gnuplot, dir, jobs, std::chrono::seconds(60));
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    std::filesystem::remove(dir / jobs[i].script);
    if (!drawn[i].ok) notes.push_back(jobs[i].output + " was not drawn: " + drawn[i].message);
  }
  return notes;
}

}  // namespace smc::output
