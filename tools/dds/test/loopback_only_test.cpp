// DDS on loopback only: once a participant exists, none of the process's IP sockets takes
// traffic from another interface; the lease folder is the user's own; a domain someone else
// uses without a lease is not leased.
#include "tools/dds/loopback_only.hpp"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "tools/dds/dds_error.hpp"
#include "tools/dds/domain_lease.hpp"
#include "tools/dds/participant.hpp"
#include "tools/testing/test_dir.hpp"
#include "tools/testing/udp_sockets.hpp"

namespace zd = zenith::dds;

namespace {

TEST(LoopbackOnly, AParticipantLeavesNoSocketOpenToOtherInterfaces) {
  const zd::DomainLease lease(204, 220);
  // A wildcard socket of our own first: the check sees it, and the confinement binds it too.
  const int own = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(own, 0);
  sockaddr_in any{};
  any.sin_family = AF_INET;
  ASSERT_EQ(::bind(own, reinterpret_cast<const sockaddr*>(&any), sizeof(any)), 0);
  EXPECT_NE(zd::sockets_open_beyond_loopback().find("UDP 0.0.0.0:"), std::string::npos);
  {
    const zd::Participant p(lease.id());
    EXPECT_EQ(zd::sockets_open_beyond_loopback(), "");
  }
  ::close(own);
}

TEST(LoopbackOnly, TheLeaseFolderIsTheUsersOwnAndPrivate) {
  const std::string dir = zd::lease_directory();
  EXPECT_EQ(dir, "/tmp/zenith-dds-domains-" + std::to_string(::geteuid()));
  struct stat st {};
  ASSERT_EQ(::lstat(dir.c_str(), &st), 0);
  EXPECT_TRUE(S_ISDIR(st.st_mode));
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  EXPECT_EQ(st.st_uid, ::geteuid());
}

std::string refusal(const std::string& dir) {
  try {
    (void)zd::private_directory(dir);
  } catch (const zd::DdsError& e) {
    return e.what();
  }
  return "trusted";
}

// A folder others may write, or a link in its place, is refused rather than trusted (another
// user could have made it first, in /tmp).
TEST(LoopbackOnly, ALockFolderOthersCouldHaveMadeIsRefused) {
  const std::string dir = zenith::testing::fresh_test_dir("zenith_dds").string();
  const std::string open_dir = dir + "/open";
  ASSERT_EQ(::mkdir(open_dir.c_str(), 0700), 0);
  ASSERT_EQ(::chmod(open_dir.c_str(), 0777), 0);
  EXPECT_NE(refusal(open_dir).find("has mode 0777: others may write it"), std::string::npos)
      << refusal(open_dir);
  const std::string link = dir + "/link";
  ASSERT_EQ(::symlink(open_dir.c_str(), link.c_str()), 0);
  EXPECT_NE(refusal(link).find("is not a folder (a link?)"), std::string::npos) << refusal(link);
  EXPECT_EQ(refusal(dir + "/fresh"), "trusted");
  struct stat st {};
  ASSERT_EQ(::lstat((dir + "/fresh").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
}

TEST(LoopbackOnly, ADomainInUseWithoutALeaseIsSkipped) {
  // Someone holds the first discovery port of domain 221 (7400 + 250 * 221 + 10).
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(7400 + 250 * 221 + 10);
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)), 0);
  const zd::DomainLease lease(221, 222);
  EXPECT_EQ(lease.id(), 222);
  ::close(fd);
}

}  // namespace

namespace {

using zenith::testing::loopback_only;
using zenith::testing::udp_sockets_of;

// ddsperf, a load the bench runs in a case's domain, with the shim preloaded: its sockets too.
TEST(LoopbackOnly, ThePreloadedShimKeepsAThirdPartyDdsProgramOnLoopback) {
  if (std::system("command -v ddsperf >/dev/null && command -v ss >/dev/null") != 0) {
    GTEST_SKIP() << "ddsperf or ss missing (tools/setup installs cyclonedds-tools, iproute2)";
  }
  const zd::DomainLease lease(204, 220);
  std::vector<std::string> args{"ddsperf", "-i", std::to_string(lease.id()), "-D", "5", "pub"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env{"CYCLONEDDS_URI=file://" + zd::config_path(),
                               std::string("LD_PRELOAD=") + ZENITH_LOOPBACK_PRELOAD};
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(::posix_spawnp(&pid, "ddsperf", nullptr, nullptr, argv.data(), envp.data()), 0);
  std::vector<std::string> sockets;
  for (int i = 0; i < 100 && sockets.size() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    sockets = udp_sockets_of(pid);
  }
  ::kill(pid, SIGTERM);
  ::waitpid(pid, nullptr, 0);
  ASSERT_GE(sockets.size(), 2u) << "ddsperf opened no sockets";
  for (const auto& s : sockets) EXPECT_TRUE(loopback_only(s)) << s;
}

}  // namespace
