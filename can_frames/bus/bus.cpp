#include "can_frames/bus/bus.hpp"

#include <fmt/format.h>

#include "can_frames/sim/sim_bus.hpp"
#include "can_frames/socketcan/socketcan_bus.hpp"

namespace zenith::can {

const char* to_string(BusStatus status) noexcept {
  switch (status) {
    case BusStatus::kOk:
      return "ok";
    case BusStatus::kTimeout:
      return "timeout";
    case BusStatus::kClosed:
      return "bus closed";
    case BusStatus::kInvalidFrame:
      return "invalid frame";
    case BusStatus::kBufferFull:
      return "transmit buffer full";
    case BusStatus::kError:
      return "I/O error";
  }
  return "unknown";
}

std::unique_ptr<Bus> open_bus(std::string_view uri, const BusOptions& options) {
  constexpr std::string_view kSocketCan = "socketcan:", kSim = "sim:";
  if (uri.starts_with(kSocketCan) && uri.size() > kSocketCan.size()) {
    return open_socketcan(uri.substr(kSocketCan.size()), options);
  }
  if (uri.starts_with(kSim) && uri.size() > kSim.size()) {
    return std::make_unique<sim::SimBus>(std::string(uri.substr(kSim.size())), options,
                                         options.observer);
  }
  throw BusError(
      fmt::format("bus '{}': expected socketcan:IFACE (e.g. socketcan:vcan0) or sim:PATH (a "
                  "zenith-canbus socket)",
                  uri));
}

}  // namespace zenith::can
