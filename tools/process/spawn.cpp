#include "tools/process/spawn.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

extern char** environ;

namespace zenith::process {
namespace {

// The kernel's struct sigaction on x86-64 (what rt_sigaction takes), not glibc's.
struct KernelSigaction {
  void* handler = nullptr;  // SIG_DFL
  unsigned long flags = 0;
  void* restorer = nullptr;
  std::uint64_t mask = 0;
};
constexpr long kKernelMaskBytes = sizeof(std::uint64_t);
constexpr int kLastSignal = 64;
constexpr std::size_t kChildStackBytes = 64 * 1024;

struct ChildContext {
  const char* path = nullptr;
  char* const* argv = nullptr;
  char* const* envp = nullptr;
  const char* stderr_path = nullptr;  // null: the parent's stderr
  int stderr_flags = 0;
  int pass_fd = -1;  // becomes fd 3
  pid_t parent = 0;
  std::uint64_t mask = 0;  // the calling thread's signal mask, restored before exec
};

// The child, on a stack of its own in the parent's memory until exec: raw system calls only, so
// that it touches neither libc's state nor a sanitizer's (both the parent's).
__attribute__((no_sanitize("address", "undefined"))) int child_main(void* arg) {
  const auto* c = static_cast<const ChildContext*>(arg);
  // A handler of the parent's run here would act on the parent's memory: its signals go back to
  // their defaults while every signal is still blocked (exec resets them only after the mask
  // has opened).
  for (int sig = 1; sig <= kLastSignal; ++sig) {
    if (sig == SIGKILL || sig == SIGSTOP) continue;
    KernelSigaction old;
    if (syscall(SYS_rt_sigaction, sig, nullptr, &old, kKernelMaskBytes) != 0) continue;
    const auto h = reinterpret_cast<std::intptr_t>(old.handler);
    if (h == reinterpret_cast<std::intptr_t>(SIG_DFL) ||
        h == reinterpret_cast<std::intptr_t>(SIG_IGN))
      continue;
    const KernelSigaction dfl;
    syscall(SYS_rt_sigaction, sig, &dfl, nullptr, kKernelMaskBytes);
  }
  syscall(SYS_rt_sigprocmask, SIG_SETMASK, &c->mask, nullptr, kKernelMaskBytes);
  // A child left behind by a bench killed at its timeout would hold its bus and CPU.
  syscall(SYS_prctl, PR_SET_PDEATHSIG, SIGTERM, 0, 0, 0);
  if (syscall(SYS_getppid) != c->parent) syscall(SYS_exit, 127);  // died before it was armed
  if (c->stderr_path != nullptr) {
    const long fd = syscall(SYS_openat, AT_FDCWD, c->stderr_path, c->stderr_flags, 0644);
    if (fd >= 0 && fd != 2) {
      syscall(SYS_dup2, fd, 2);
      syscall(SYS_close, fd);
    }
  }
  // Only stdio (and the descriptor passed) goes along: the parent's DDS sockets, inherited,
  // would be shared with the child and swallow discovery traffic meant for the parent.
  unsigned first_closed = 3;
  if (c->pass_fd >= 0) {
    if (c->pass_fd != 3 && syscall(SYS_dup2, c->pass_fd, 3) != 3) syscall(SYS_exit, 127);
    syscall(SYS_fcntl, 3, F_SETFD, 0);  // a dup2 to itself keeps close-on-exec
    first_closed = 4;
  }
  syscall(SYS_close_range, first_closed, ~0U, 0U);
  syscall(SYS_execve, c->path, c->argv, c->envp);
  syscall(SYS_exit, 127);
  return 127;
}

// PATH lookup as execvp does it, in the parent (the child cannot allocate).
std::string resolve(const std::string& program) {
  if (program.find('/') != std::string::npos) return program;
  const char* env = std::getenv("PATH");
  const std::string path = env != nullptr && *env != '\0' ? env : "/usr/local/bin:/usr/bin:/bin";
  std::size_t from = 0;
  while (from <= path.size()) {
    const std::size_t colon = std::min(path.find(':', from), path.size());
    const std::string dir = path.substr(from, colon - from);
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    from = colon + 1;
  }
  return program;  // exec fails: the child ends with 127
}

}  // namespace

pid_t spawn(const SpawnSpec& spec) {
  // Everything the child reads is made here.
  const std::string path = resolve(spec.program);
  std::vector<std::string> args{spec.program};
  args.insert(args.end(), spec.args.begin(), spec.args.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> extra = spec.extra_env;
  std::vector<char*> envp;
  for (char** e = environ; *e != nullptr; ++e) envp.push_back(*e);
  for (std::string& e : extra) envp.push_back(e.data());
  envp.push_back(nullptr);

  ChildContext c;
  c.path = path.c_str();
  c.argv = argv.data();
  c.envp = envp.data();
  if (!spec.stderr_path.empty()) {
    c.stderr_path = spec.stderr_path.c_str();
    c.stderr_flags = O_WRONLY | O_CREAT | O_CLOEXEC | (spec.append_stderr ? O_APPEND : O_TRUNC);
  }
  if (spec.pass_fd >= 0 && (spec.pass_fd <= 2 || ::fcntl(spec.pass_fd, F_GETFD) < 0)) {
    throw std::system_error(EBADF, std::generic_category(),
                            "spawn " + spec.program + ": descriptor " +
                                std::to_string(spec.pass_fd) +
                                " to pass is not an open one above 2");
  }
  c.pass_fd = spec.pass_fd;
  c.parent = ::getpid();
  const auto stack = std::make_unique<char[]>(kChildStackBytes);

  // Every signal blocked in this thread until the child has exec'd (glibc's own included, which
  // pthread_sigmask leaves open): none may run a handler in the child.
  const std::uint64_t all = ~std::uint64_t{0};
  syscall(SYS_rt_sigprocmask, SIG_SETMASK, &all, &c.mask, kKernelMaskBytes);
  const pid_t pid =
      ::clone(child_main, stack.get() + kChildStackBytes, CLONE_VM | CLONE_VFORK | SIGCHLD, &c);
  const int e = errno;
  syscall(SYS_rt_sigprocmask, SIG_SETMASK, &c.mask, nullptr, kKernelMaskBytes);
  if (pid < 0) throw std::system_error(e, std::generic_category(), "spawn " + spec.program);
  return pid;
}

}  // namespace zenith::process
