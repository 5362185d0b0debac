#include "tools/process/spawn.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <pthread.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "tools/process/child_exit.hpp"

namespace {

namespace fs = std::filesystem;
using zenith::process::spawn;
using zenith::process::SpawnSpec;

// The child's wait status, or -1 when it did not end within 10 s (then it is killed).
int wait_for(pid_t pid) {
  if (!zenith::process::wait_child_exit(pid, std::chrono::milliseconds(10'000))) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    return -1;
  }
  int status = 0;
  return ::waitpid(pid, &status, 0) == pid ? status : -1;
}

int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Spawn : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("zenith-spawn-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // sh -c SCRIPT with $1 = the output file.
  SpawnSpec shell(const std::string& script) const {
    SpawnSpec s;
    s.program = "sh";  // looked up in PATH
    s.args = {"-c", script, "sh", out().string()};
    return s;
  }
  fs::path out() const { return dir_ / "out.txt"; }
  fs::path dir_;
};

TEST_F(Spawn, RunsTheProgramWithItsArgumentsAndTheAddedEnvironment) {
  SpawnSpec s = shell("printf '%s|%s|%s' \"$0\" \"$ZENITH_SPAWN_A\" \"$HOME\" > \"$1\"");
  s.extra_env = {"ZENITH_SPAWN_A=42"};
  ASSERT_EQ(exit_code(wait_for(spawn(s))), 0);
  const char* home = std::getenv("HOME");
  EXPECT_EQ(read_file(out()), std::string("sh|42|") + (home != nullptr ? home : ""));
}

TEST_F(Spawn, ItsExitStatusIsTheParents) {
  EXPECT_EQ(exit_code(wait_for(spawn(shell("exit 9")))), 9);
}

TEST_F(Spawn, AProgramThatCannotRunEndsTheChildWith127) {
  SpawnSpec s;
  s.program = (dir_ / "no-such-program").string();
  EXPECT_EQ(exit_code(wait_for(spawn(s))), 127);
  s.program = "zenith-no-such-program-in-path";
  EXPECT_EQ(exit_code(wait_for(spawn(s))), 127);
}

TEST_F(Spawn, StderrGoesToItsLogTruncatedOrAppended) {
  SpawnSpec s = shell("echo one >&2");
  s.stderr_path = (dir_ / "err.log").string();
  ASSERT_EQ(exit_code(wait_for(spawn(s))), 0);
  s.append_stderr = true;
  ASSERT_EQ(exit_code(wait_for(spawn(s))), 0);
  EXPECT_EQ(read_file(dir_ / "err.log"), "one\none\n");
  s.append_stderr = false;
  ASSERT_EQ(exit_code(wait_for(spawn(s))), 0);
  EXPECT_EQ(read_file(dir_ / "err.log"), "one\n");
}

TEST_F(Spawn, OnlyStdioGoesAlong) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);  // inheritable: no O_CLOEXEC
  const std::string script = "for fd in " + std::to_string(fds[0]) + " " + std::to_string(fds[1]) +
                             "; do if [ -e /proc/self/fd/$fd ]; then echo open; else echo "
                             "closed; fi; done > \"$1\"";
  const int status = wait_for(spawn(shell(script)));
  ::close(fds[0]);
  ::close(fds[1]);
  ASSERT_EQ(exit_code(status), 0);
  EXPECT_EQ(read_file(out()), "closed\nclosed\n");
}

// The descriptor passed is the child's fd 3, even when it was close-on-exec; the rest stay shut.
TEST_F(Spawn, ThePassedDescriptorIsTheChildsFd3) {
  int fds[2];
  ASSERT_EQ(::pipe2(fds, O_CLOEXEC), 0);
  int other[2];
  ASSERT_EQ(::pipe(other), 0);
  SpawnSpec s =
      shell("echo through >&3; if [ -e /proc/self/fd/" + std::to_string(other[1]) + " ] && [ " +
            std::to_string(other[1]) + " != 3 ]; then echo open; else echo closed; fi > \"$1\"");
  s.pass_fd = fds[1];
  const int status = wait_for(spawn(s));
  ::close(fds[1]);
  ::close(other[0]);
  ::close(other[1]);
  char buf[32] = {};
  const ssize_t n = ::read(fds[0], buf, sizeof(buf) - 1);
  ::close(fds[0]);
  ASSERT_EQ(exit_code(status), 0);
  EXPECT_EQ(std::string(buf, n > 0 ? static_cast<std::size_t>(n) : 0), "through\n");
  EXPECT_EQ(read_file(out()), "closed\n");
}

TEST_F(Spawn, APassedDescriptorThatIsNotOpenIsRefused) {
  SpawnSpec s = shell("exit 0");
  s.pass_fd = 1000;
  EXPECT_THROW(spawn(s), std::system_error);
  s.pass_fd = 2;
  EXPECT_THROW(spawn(s), std::system_error);
}

TEST_F(Spawn, TheChildHasTheCallingThreadsSignalMask) {
  sigset_t usr2, old;
  sigemptyset(&usr2);
  sigaddset(&usr2, SIGUSR2);
  ASSERT_EQ(::pthread_sigmask(SIG_BLOCK, &usr2, &old), 0);
  std::string mine;
  {
    std::ifstream status("/proc/thread-self/status");
    for (std::string line; std::getline(status, line);) {
      if (line.starts_with("SigBlk:")) mine = line + "\n";
    }
  }
  SpawnSpec s;  // not through sh, which clears its mask
  s.program = "sed";
  s.args = {"-n", "/^SigBlk/w " + out().string(), "/proc/self/status"};
  const int status = wait_for(spawn(s));
  ::pthread_sigmask(SIG_SETMASK, &old, nullptr);
  ASSERT_EQ(exit_code(status), 0);
  // This thread's mask with SIGUSR2 (bit 11) in it, not the block-all the spawn runs under.
  ASSERT_NE(mine.find("800\n"), std::string::npos) << mine;
  EXPECT_EQ(read_file(out()), mine);
}

TEST_F(Spawn, TheChildGetsSigtermWhenItsThreadEnds) {
  // As with fork, the parent-death signal follows the thread that made the child.
  pid_t pid = -1;
  std::thread t([&] {
    SpawnSpec s;
    s.program = "sleep";
    s.args = {"30"};
    pid = spawn(s);
  });
  t.join();
  ASSERT_GT(pid, 0);
  const int status = wait_for(pid);
  ASSERT_NE(status, -1) << "still running after 10 s";
  ASSERT_TRUE(WIFSIGNALED(status)) << status;
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
}

}  // namespace
