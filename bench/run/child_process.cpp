#include "bench/run/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>
#include <thread>

extern char** environ;

namespace zenith::bench {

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
    const int fd = ::open(stderr_log.c_str(), flags, 0644);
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

void ChildProcess::stop(std::chrono::milliseconds grace) {
  if (exited()) return;
  kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (!exited()) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid_, SIGKILL);
      int st = 0;
      waitpid(pid_, &st, 0);
      pid_ = -1;
      status_ = st;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace zenith::bench
