#include "tools/dds/loopback_only.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <net/if.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include "tools/dds/dds_error.hpp"

namespace zenith::dds {
namespace {

constexpr char kLoopbackDevice[] = "lo";

bool is_ip_socket(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISSOCK(st.st_mode)) return false;
  int family = 0;
  socklen_t len = sizeof(family);
  if (::getsockopt(fd, SOL_SOCKET, SO_DOMAIN, &family, &len) != 0) return false;
  return family == AF_INET || family == AF_INET6;
}

std::string bound_device(int fd) {
  char name[IFNAMSIZ + 1] = {};
  socklen_t len = IFNAMSIZ;
  if (::getsockopt(fd, SOL_SOCKET, SO_BINDTODEVICE, name, &len) != 0) return {};
  return std::string(name, ::strnlen(name, IFNAMSIZ));
}

struct BoundAddress {
  std::string text;  ///< "0.0.0.0:7410"
  bool loopback = false;
};

BoundAddress bound_address(int fd) {
  sockaddr_storage a{};
  socklen_t len = sizeof(a);
  BoundAddress out;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) return out;
  char host[INET6_ADDRSTRLEN] = {};
  if (a.ss_family == AF_INET) {
    const auto* v4 = reinterpret_cast<const sockaddr_in*>(&a);
    ::inet_ntop(AF_INET, &v4->sin_addr, host, sizeof(host));
    out.loopback = (ntohl(v4->sin_addr.s_addr) >> 24) == 127;
    out.text = fmt::format("{}:{}", host, ntohs(v4->sin_port));
  } else {
    const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&a);
    ::inet_ntop(AF_INET6, &v6->sin6_addr, host, sizeof(host));
    out.loopback = IN6_IS_ADDR_LOOPBACK(&v6->sin6_addr);
    out.text = fmt::format("[{}]:{}", host, ntohs(v6->sin6_port));
  }
  return out;
}

std::string socket_kind(int fd) {
  int type = 0;
  socklen_t len = sizeof(type);
  ::getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len);
  return type == SOCK_DGRAM ? "UDP" : type == SOCK_STREAM ? "TCP" : "IP";
}

template <typename F>
void for_each_fd(const std::string& fd_dir, F&& f) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(fd_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    f(std::stoi(name));
  }
}

}  // namespace

int confine_sockets_to_loopback() {
  int bound = 0;
  for_each_fd("/proc/self/fd", [&](int fd) {
    if (!is_ip_socket(fd) || !bound_device(fd).empty()) return;
    if (::setsockopt(fd, SOL_SOCKET, SO_BINDTODEVICE, kLoopbackDevice,
                     sizeof(kLoopbackDevice) - 1) != 0) {
      throw DdsError(
          fmt::format("cannot keep the DDS socket {} ({} {}) on loopback: "
                      "SO_BINDTODEVICE lo: {}",
                      fd, socket_kind(fd), bound_address(fd).text, std::strerror(errno)));
    }
    ++bound;
  });
  return bound;
}

std::string sockets_open_beyond_loopback() {
  std::string out;
  for_each_fd("/proc/self/fd", [&](int fd) {
    if (!is_ip_socket(fd)) return;
    const BoundAddress a = bound_address(fd);
    const std::string device = bound_device(fd);
    if (device == kLoopbackDevice || a.loopback) return;
    out += fmt::format("fd {}: {} {}, {}\n", fd, socket_kind(fd), a.text,
                       device.empty() ? "no device" : "device " + device);
  });
  return out;
}

}  // namespace zenith::dds
