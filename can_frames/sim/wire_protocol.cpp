#include "can_frames/sim/wire_protocol.hpp"

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <fmt/format.h>

namespace zenith::can::sim {

const char* fault_action_name(FaultAction a) noexcept {
  switch (a) {
    case FaultAction::kDrop:
      return "drop";
    case FaultAction::kDelay:
      return "delay";
    case FaultAction::kCorrupt:
      return "corrupt";
    case FaultAction::kErrorFrame:
      return "error-frame";
    case FaultAction::kBusOff:
      return "bus-off";
    case FaultAction::kBabble:
      return "babble";
  }
  return "unknown";
}

std::string fault_rule_error(const FaultRule& rule) {
  if (rule.probability_ppm > kProbabilityPpmAll) {
    return fmt::format(
        "fault rule: probability {} ppm is above {} ppm (1e6 ppm: every matching frame)",
        rule.probability_ppm, kProbabilityPpmAll);
  }
  if (!acts_on_frames(rule.action) && rule.probability_ppm != kProbabilityPpmAll) {
    return fmt::format(
        "fault rule: a probability ({} ppm) applies to drop, delay and corrupt only, not to {}",
        rule.probability_ppm, fault_action_name(rule.action));
  }
  return {};
}

std::size_t wire_size(const WireMessage& m) noexcept {
  switch (m.type) {
    case MsgType::kHello:
    case MsgType::kFilters:
    case MsgType::kWakeFilters:
      return offsetof(WireMessage, filters) + m.n * sizeof(CanFilter);
    case MsgType::kFaultAdd:
      return offsetof(WireMessage, fault) + sizeof(FaultRule);
    case MsgType::kStats:
      return offsetof(WireMessage, stats) + sizeof(StatsRecord);
    default:
      return offsetof(WireMessage, filters);
  }
}

bool is_well_formed(const WireMessage& m, std::size_t len) noexcept {
  return len >= offsetof(WireMessage, filters) && len <= sizeof(WireMessage) &&
         m.n <= kMaxFilters && len >= wire_size(m);
}

int send_message(int fd, const WireMessage& m, bool nonblocking) noexcept {
  for (;;) {
    const ssize_t r = ::send(fd, &m, wire_size(m), MSG_NOSIGNAL | (nonblocking ? MSG_DONTWAIT : 0));
    if (r >= 0) return 0;
    if (errno != EINTR) return errno;
  }
}

int send_messages(int fd, const WireMessage* const* messages, std::size_t count, bool nonblocking,
                  std::size_t& sent) noexcept {
  constexpr std::size_t kBatch = 64;
  sent = 0;
  while (sent < count) {
    mmsghdr hdrs[kBatch] = {};
    iovec iovs[kBatch];
    const std::size_t n = std::min(kBatch, count - sent);
    for (std::size_t i = 0; i < n; ++i) {
      iovs[i] = {const_cast<WireMessage*>(messages[sent + i]), wire_size(*messages[sent + i])};
      hdrs[i].msg_hdr.msg_iov = &iovs[i];
      hdrs[i].msg_hdr.msg_iovlen = 1;
    }
    const int r = ::sendmmsg(fd, hdrs, static_cast<unsigned>(n),
                             MSG_NOSIGNAL | (nonblocking ? MSG_DONTWAIT : 0));
    if (r < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    sent += static_cast<std::size_t>(r);
  }
  return 0;
}

int receive_messages(int fd, WireMessage* messages, std::size_t capacity, bool nonblocking,
                     std::size_t& received) noexcept {
  constexpr std::size_t kBatch = 64;
  received = 0;
  mmsghdr hdrs[kBatch] = {};
  iovec iovs[kBatch];
  const std::size_t n = std::min(kBatch, capacity);
  for (std::size_t i = 0; i < n; ++i) {
    iovs[i] = {&messages[i], sizeof(WireMessage)};
    hdrs[i].msg_hdr.msg_iov = &iovs[i];
    hdrs[i].msg_hdr.msg_iovlen = 1;
  }
  for (;;) {
    const int r = ::recvmmsg(fd, hdrs, static_cast<unsigned>(n),
                             nonblocking ? MSG_DONTWAIT : MSG_WAITFORONE, nullptr);
    if (r < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (r == 0) return ECONNRESET;
    for (int i = 0; i < r; ++i) {
      // A zero-length datagram is the peer's orderly close on SOCK_SEQPACKET.
      if (hdrs[i].msg_len == 0) {
        received = static_cast<std::size_t>(i);
        return received == 0 ? ECONNRESET : 0;
      }
      if (!is_well_formed(messages[i], hdrs[i].msg_len)) return EPROTO;
    }
    received = static_cast<std::size_t>(r);
    return 0;
  }
}

int send_message_with_fds(int fd, const WireMessage& m, const int* fds,
                          std::size_t count) noexcept {
  constexpr std::size_t kMaxFds = 4;
  if (count > kMaxFds) return EINVAL;
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int) * kMaxFds)] = {};
  iovec iov{const_cast<WireMessage*>(&m), wire_size(m)};
  msghdr h{};
  h.msg_iov = &iov;
  h.msg_iovlen = 1;
  if (count > 0) {
    h.msg_control = control;
    h.msg_controllen = CMSG_SPACE(sizeof(int) * count);
    cmsghdr* c = CMSG_FIRSTHDR(&h);
    c->cmsg_level = SOL_SOCKET;
    c->cmsg_type = SCM_RIGHTS;
    c->cmsg_len = CMSG_LEN(sizeof(int) * count);
    std::memcpy(CMSG_DATA(c), fds, sizeof(int) * count);
  }
  for (;;) {
    if (::sendmsg(fd, &h, MSG_NOSIGNAL) >= 0) return 0;
    if (errno != EINTR) return errno;
  }
}

int receive_message_with_fds(int fd, WireMessage& m, int* fds, std::size_t max_fds,
                             std::size_t& received_fds) noexcept {
  constexpr std::size_t kMaxFds = 4;
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int) * kMaxFds)] = {};
  iovec iov{&m, sizeof(m)};
  msghdr h{};
  h.msg_iov = &iov;
  h.msg_iovlen = 1;
  h.msg_control = control;
  h.msg_controllen = sizeof(control);
  received_fds = 0;
  ssize_t r;
  do {
    r = ::recvmsg(fd, &h, MSG_CMSG_CLOEXEC);
  } while (r < 0 && errno == EINTR);
  if (r < 0) return errno;
  // Keep what fits, close the rest: descriptors must never leak.
  for (cmsghdr* c = CMSG_FIRSTHDR(&h); c; c = CMSG_NXTHDR(&h, c)) {
    if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_RIGHTS) continue;
    const std::size_t n = (c->cmsg_len - CMSG_LEN(0)) / sizeof(int);
    for (std::size_t i = 0; i < n; ++i) {
      int passed = -1;
      std::memcpy(&passed, CMSG_DATA(c) + i * sizeof(int), sizeof(int));
      if (received_fds < max_fds) {
        fds[received_fds++] = passed;
      } else {
        ::close(passed);
      }
    }
  }
  if (r == 0) return ECONNRESET;
  if (!is_well_formed(m, static_cast<std::size_t>(r))) return EPROTO;
  return 0;
}

int listen_on_socket_path(const std::string& path, bool nonblocking) noexcept {
  sockaddr_un addr{};
  if (path.size() >= sizeof(addr.sun_path)) {
    errno = ENAMETOOLONG;
    return -1;
  }
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size());
  const int fd =
      ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC | (nonblocking ? SOCK_NONBLOCK : 0), 0);
  if (fd < 0) return -1;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 || ::listen(fd, 64) != 0 ||
      ::chmod(path.c_str(), 0600) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    return -1;
  }
  return fd;
}

int receive_message(int fd, WireMessage& m, bool nonblocking) noexcept {
  for (;;) {
    const ssize_t r = ::recv(fd, &m, sizeof(m), nonblocking ? MSG_DONTWAIT : 0);
    if (r == 0) return ECONNRESET;
    if (r < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (!is_well_formed(m, static_cast<std::size_t>(r))) return EPROTO;
    return 0;
  }
}

}  // namespace zenith::can::sim
