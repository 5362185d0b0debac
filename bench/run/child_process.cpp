#include "bench/run/child_process.hpp"

#include "tools/process/child_exit.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <deque>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

extern char** environ;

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
  std::vector<std::string> all{path};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_copy = env;
  std::vector<char*> envp;
  for (char** e = environ; *e != nullptr; ++e) envp.push_back(*e);
  for (auto& e : env_copy) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the bench died before the signal was armed
    const int flags = O_WRONLY | O_CREAT | (append_log ? O_APPEND : O_TRUNC);
    const int fd = stderr_log.empty() ? -1 : ::open(stderr_log.c_str(), flags, 0644);
    if (fd >= 0) {
      dup2(fd, 2);
      close(fd);
    }
    // Only stdio goes along: the bench's DDS sockets, inherited, would be shared with the
    // child and swallow discovery traffic meant for the bench.
    close_range(3, ~0U, 0);
    // A name without a slash is looked up in PATH (stress-ng, ddsperf).
    execvpe(argv[0], argv.data(), envp.data());
    _exit(127);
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

void ChildProcess::signal(int sig) const {
  if (pid_ > 0) kill(pid_, sig);
}

bool ChildProcess::wait_exited(std::chrono::milliseconds timeout) {
  if (exited()) return true;
  (void)process::wait_child_exit(pid_, timeout);
  return exited();
}

void ChildProcess::stop(std::chrono::milliseconds grace) {
  if (exited()) return;
  kill(pid_, SIGTERM);
  if (wait_exited(grace)) return;
  kill(pid_, SIGKILL);
  int st = 0;
  waitpid(pid_, &st, 0);
  pid_ = -1;
  status_ = st;
}

}  // namespace zenith::bench
