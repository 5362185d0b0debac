#include "can_frames/sim/wire_protocol.hpp"

#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace zenith::can::sim {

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
      if (hdrs[i].msg_len < offsetof(WireMessage, filters) || messages[i].n > kMaxFilters)
        return EPROTO;
    }
    received = static_cast<std::size_t>(r);
    return 0;
  }
}

int receive_message(int fd, WireMessage& m, bool nonblocking) noexcept {
  for (;;) {
    const ssize_t r = ::recv(fd, &m, sizeof(m), nonblocking ? MSG_DONTWAIT : 0);
    if (r == 0) return ECONNRESET;
    if (r < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (static_cast<std::size_t>(r) < offsetof(WireMessage, filters)) return EPROTO;
    if (m.n > kMaxFilters) return EPROTO;
    return 0;
  }
}

}  // namespace zenith::can::sim
