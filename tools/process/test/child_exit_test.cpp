#include "tools/process/child_exit.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>

namespace {

using std::chrono::milliseconds;

pid_t child_sleeping(unsigned ms) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::usleep(ms * 1000);
    ::_exit(7);
  }
  return pid;
}

TEST(ChildExit, AChildThatEndsIsSeenAndLeftToReap) {
  const pid_t pid = child_sleeping(20);
  ASSERT_GT(pid, 0);
  EXPECT_TRUE(zenith::process::wait_child_exit(pid, milliseconds(10'000)));
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, WNOHANG), pid);  // not reaped by the wait
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 7);
}

TEST(ChildExit, AChildStillRunningAtTheTimeoutIsNotEnded) {
  const pid_t pid = child_sleeping(60'000);
  ASSERT_GT(pid, 0);
  EXPECT_FALSE(zenith::process::wait_child_exit(pid, milliseconds(20)));
  ::kill(pid, SIGKILL);
  EXPECT_TRUE(zenith::process::wait_child_exit(pid, milliseconds(10'000)));
  ::waitpid(pid, nullptr, 0);
}

TEST(ChildExit, NoChildIsEnded) {
  EXPECT_TRUE(zenith::process::wait_child_exit(0, milliseconds(1)));
  EXPECT_TRUE(zenith::process::wait_child_exit(-1, milliseconds(1)));
  // A child reaped already is not waited for (a minute's timeout would fail the test's own).
  const pid_t pid = child_sleeping(0);
  ASSERT_GT(pid, 0);
  ASSERT_EQ(::waitpid(pid, nullptr, 0), pid);
  EXPECT_TRUE(zenith::process::wait_child_exit(pid, milliseconds(60'000)));
}

}  // namespace
