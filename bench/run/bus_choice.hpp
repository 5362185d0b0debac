// Which bus a case runs on (`zenith-bench run --bus auto|sim|socketcan:IFACE`):
// auto takes vcan0 through SocketCAN for real-time cases where the kernel has it, and the
// built-in bus otherwise; virtual time always needs the built-in bus.
#pragma once

#include <string>

#include "bench/cases/test_case.hpp"

namespace zenith::bench {

struct BusChoice {
  std::string bus;     ///< "sim" or "socketcan:IFACE"
  std::string reason;  ///< why, for the console ("no CAN in this kernel: ...")
};

/// What the kernel offers: empty when `iface` can be used through SocketCAN, else why not.
std::string socketcan_unavailable(const std::string& iface);

/// The bus for a case in `time` from the --bus option. Throws std::invalid_argument for an
/// option that is none of auto, sim, socketcan:IFACE.
BusChoice choose_bus(const std::string& option, TimeMode time);

/// The same, with the kernel's answer given (for tests).
BusChoice choose_bus(const std::string& option, TimeMode time, const std::string& unavailable);

}  // namespace zenith::bench
