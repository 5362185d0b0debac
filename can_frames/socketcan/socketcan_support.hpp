// Can this machine do SocketCAN, and does an interface exist? For `--bus auto` and for the
// tests' decision to skip (many kernels have no CAN: CI machines, cloud and WSL kernels,
// containers).
#pragma once

#include <string>
#include <string_view>

namespace zenith::can {

struct SocketCanSupport {
  bool available = false;  ///< socket(PF_CAN, SOCK_RAW, CAN_RAW) succeeds
  int error_number = 0;    ///< errno when not available (EAFNOSUPPORT: no CAN in the kernel)
  std::string reason;  ///< strerror(error_number), e.g. "Address family not supported by protocol"
};

/// Opens and closes a raw CAN socket.
SocketCanSupport probe_socketcan();

/// True when a network interface of that name exists (of any type, up or down). Works without
/// CAN support in the kernel.
bool interface_exists(std::string_view name);

}  // namespace zenith::can
