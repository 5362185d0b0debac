#include "can_frames/sim/wire_protocol.hpp"

#include <sys/socket.h>

#include <cerrno>
#include <cstring>

namespace zenith::can::sim {

std::size_t wire_size(const WireMessage& m) noexcept {
  switch (m.type) {
    case MsgType::kHello:
    case MsgType::kFilters:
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
