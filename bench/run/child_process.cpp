#include "bench/run/child_process.hpp"

#include "tools/process/child_exit.hpp"
#include "tools/process/spawn.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <deque>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

namespace zenith::bench {

std::string describe_wait_status(int status) {
  if (status < 0) return "still running";
  if (WIFEXITED(status)) return fmt::format("exit status {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const char* name = sigabbrev_np(WTERMSIG(status));
    return fmt::format("signal {} (SIG{})", WTERMSIG(status), name != nullptr ? name : "?");
  }
  return fmt::format("wait status {}", status);
}

std::string log_tail(const std::filesystem::path& path, int lines, std::size_t max_chars) {
  std::ifstream in(path);
  if (!in) return {};
  // Only the end matters, and a log can be long: read its last 64 KiB.
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  constexpr std::streamoff kTailBytes = 64 * 1024;
  in.seekg(size > kTailBytes ? size - kTailBytes : 0);
  std::deque<std::string> last;
  std::string line;
  if (size > kTailBytes) std::getline(in, line);  // a partial first line
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line.size() > max_chars) line = line.substr(0, max_chars) + " ...";
    last.push_back(line);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string out;
  for (const auto& l : last) out += (out.empty() ? "" : " | ") + l;
  return out;
}

ChildProcess::ChildProcess(const std::string& path, const std::vector<std::string>& args,
                           const std::filesystem::path& stderr_log, bool append_log,
                           const std::vector<std::string>& env) {
  // Not fork(): it would copy the bench's page tables and write-protect its pages
  // (tools/process/spawn.hpp). A name without a slash is looked up in PATH (stress-ng, ddsperf).
  process::SpawnSpec spec;
  spec.program = path;
  spec.args = args;
  spec.extra_env = env;
  spec.stderr_path = stderr_log.string();
  spec.append_stderr = append_log;
  try {
    pid_ = process::spawn(spec);
  } catch (const std::system_error& e) {
    throw std::runtime_error(fmt::format("cannot start {}: {}", path, e.what()));
  }
}

bool ChildProcess::exited() {
  if (pid_ <= 0) return true;
  int st = 0;
  if (waitpid(pid_, &st, WNOHANG) == pid_) {
    pid_ = -1;
    status_ = st;
    return true;
  }
  return false;
}

void ChildProcess::signal(int sig) {
  if (pid_ <= 0) return;
  kill(pid_, sig);
  terminated_ = terminated_ || sig == SIGTERM;
}

bool ChildProcess::wait_exited(std::chrono::milliseconds timeout) {
  if (exited()) return true;
  (void)process::wait_child_exit(pid_, timeout);
  return exited();
}

void ChildProcess::stop(std::chrono::milliseconds grace) {
  if (exited()) return;
  if (!terminated_) signal(SIGTERM);
  if (wait_exited(grace)) return;
  kill(pid_, SIGKILL);
  int st = 0;
  waitpid(pid_, &st, 0);
  pid_ = -1;
  status_ = st;
}

}  // namespace zenith::bench
