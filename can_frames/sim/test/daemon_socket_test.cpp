// The daemon's socket made by whoever starts it (zenith-canbus --listen-fd, as DaemonProcess
// does): a client that connects before the daemon exists is served once it is up; one whose
// daemon dies first is refused, not left waiting; a descriptor that is not a listening socket
// on --socket is refused with what is wrong.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "can_frames/bus/bus.hpp"
#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/sim_bus.hpp"
#include "can_frames/sim/wire_protocol.hpp"
#include "tools/process/child_exit.hpp"
#include "tools/process/spawn.hpp"

namespace zenith::can::sim {
namespace {

struct PrivateDir {
  PrivateDir() {
    char tmpl[] = "/tmp/zenith-daemon-socket-test-XXXXXX";
    EXPECT_NE(::mkdtemp(tmpl), nullptr);
    path = tmpl;
  }
  ~PrivateDir() { std::filesystem::remove_all(path); }
  std::string socket() const { return path + "/bus.sock"; }
  std::string path;
};

sockaddr_un address(const std::string& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strncpy(a.sun_path, path.c_str(), sizeof(a.sun_path) - 1);
  return a;
}

int listening_socket(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  const sockaddr_un a = address(path);
  EXPECT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)), 0) << path;
  EXPECT_EQ(::listen(fd, 8), 0);
  return fd;
}

// zenith-canbus on `socket` with `fd` passed as its fd 3; its exit status, its stderr.
std::pair<int, std::string> run_daemon(const PrivateDir& dir, int fd, const std::string& socket) {
  process::SpawnSpec spec;
  spec.program = ZENITH_CANBUS_PATH;
  spec.args = {"--socket", socket, "--listen-fd", "3"};
  spec.pass_fd = fd;
  spec.stderr_path = dir.path + "/stderr";
  const pid_t pid = process::spawn(spec);
  EXPECT_TRUE(process::wait_child_exit(pid, std::chrono::milliseconds(10'000)));
  int status = 0;
  ::waitpid(pid, &status, 0);
  std::string err;
  if (std::FILE* f = std::fopen(spec.stderr_path.c_str(), "r")) {
    std::array<char, 512> buf{};
    err.assign(buf.data(), std::fread(buf.data(), 1, buf.size(), f));
    std::fclose(f);
  }
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, err};
}

TEST(DaemonSocket, AClientThatConnectedBeforeTheDaemonExistedIsServed) {
  PrivateDir dir;
  const int listener = listening_socket(dir.socket());
  // Connected, and its HELLO sent, with no daemon anywhere yet: it waits in the backlog.
  const int client = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  const sockaddr_un a = address(dir.socket());
  ASSERT_EQ(::connect(client, reinterpret_cast<const sockaddr*>(&a), sizeof(a)), 0);
  WireMessage hello;
  hello.type = MsgType::kHello;
  hello.arg = kProtocolVersion;
  hello.flags = kHelloControl;
  std::snprintf(hello.name, sizeof(hello.name), "control");
  ASSERT_EQ(send_message(client, hello, false), 0);

  process::SpawnSpec spec;
  spec.program = ZENITH_CANBUS_PATH;
  spec.args = {"--socket", dir.socket(), "--listen-fd", "3"};
  spec.pass_fd = listener;
  const pid_t pid = process::spawn(spec);
  ::close(listener);
  WireMessage welcome;
  std::array<int, 2> fds{-1, -1};
  std::size_t nfds = 0;
  EXPECT_EQ(receive_message_with_fds(client, welcome, fds.data(), fds.size(), nfds), 0);
  EXPECT_EQ(welcome.type, MsgType::kWelcome);
  for (std::size_t i = 0; i < nfds; ++i) ::close(fds[i]);
  ::close(client);
  // A participant joins the same daemon the usual way.
  {
    BusOptions o;
    o.client_name = "node";
    SimBus bus(dir.socket(), o);
    EXPECT_EQ(bus.uri(), "sim:" + dir.socket());
  }
  ::kill(pid, SIGTERM);
  EXPECT_TRUE(process::wait_child_exit(pid, std::chrono::milliseconds(10'000)));
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
}

TEST(DaemonSocket, AClientOfADaemonThatDiesFirstIsRefusedNotLeftWaiting) {
  // --spin-us out of range: the daemon ends at its start, before it takes any connection.
  DaemonProcess daemon(ZENITH_CANBUS_PATH, true, {"--spin-us", "99999"});
  BusOptions o;
  o.client_name = "node";
  EXPECT_THROW(SimBus(daemon.socket_path(), o), BusError);
  EXPECT_EQ(daemon.wait_exit(10'000), 2);
}

TEST(DaemonSocket, ADescriptorThatIsNotAListeningSocketOnItsPathIsRefused) {
  PrivateDir dir;
  {  // not a socket
    int pipe_fds[2];
    ASSERT_EQ(::pipe(pipe_fds), 0);
    const auto [code, err] = run_daemon(dir, pipe_fds[0], dir.socket());
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    EXPECT_EQ(code, 2);
    EXPECT_NE(err.find("--listen-fd 3: "), std::string::npos) << err;
  }
  {  // a socket bound elsewhere
    const int fd = listening_socket(dir.path + "/other.sock");
    const auto [code, err] = run_daemon(dir, fd, dir.socket());
    ::close(fd);
    EXPECT_EQ(code, 2);
    EXPECT_NE(err.find("bound to '" + dir.path + "/other.sock', not to --socket " + dir.socket()),
              std::string::npos)
        << err;
  }
  {  // bound but not listening
    const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
    const sockaddr_un a = address(dir.socket());
    ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)), 0);
    const auto [code, err] = run_daemon(dir, fd, dir.socket());
    ::close(fd);
    EXPECT_EQ(code, 2);
    EXPECT_NE(err.find("not a listening Unix SOCK_SEQPACKET socket"), std::string::npos) << err;
  }
}

}  // namespace
}  // namespace zenith::can::sim
