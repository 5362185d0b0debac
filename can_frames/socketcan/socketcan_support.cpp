#include "can_frames/socketcan/socketcan_support.hpp"

#include <linux/can.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace zenith::can {

SocketCanSupport probe_socketcan() {
  SocketCanSupport support;
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    support.error_number = errno;
    support.reason = std::strerror(support.error_number);
    return support;
  }
  close(fd);
  support.available = true;
  return support;
}

bool interface_exists(std::string_view name) {
  if (name.empty() || name.size() >= IF_NAMESIZE) return false;
  char buffer[IF_NAMESIZE] = {};
  name.copy(buffer, name.size());
  return if_nametoindex(buffer) != 0;
}

}  // namespace zenith::can
