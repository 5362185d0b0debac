#include "bench/run/bus_choice.hpp"

#include <fmt/format.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#ifndef AF_CAN
#define AF_CAN 29
#endif

namespace zenith::bench {
namespace {

constexpr const char* kAutoInterface = "vcan0";
constexpr int kCanRaw = 1;  // CAN_RAW from linux/can.h

}  // namespace

std::string socketcan_unavailable(const std::string& iface) {
  const int fd = ::socket(AF_CAN, SOCK_RAW, kCanRaw);
  if (fd < 0)
    return fmt::format("no CAN in this kernel (socket(AF_CAN): {})", std::strerror(errno));
  ::close(fd);
  if (if_nametoindex(iface.c_str()) == 0) return fmt::format("no interface {}", iface);
  return {};
}

BusChoice choose_bus(const std::string& option, TimeMode time) {
  if (option == "auto" && time == TimeMode::kRealtime) {
    return choose_bus(option, time, socketcan_unavailable(kAutoInterface));
  }
  return choose_bus(option, time, "");
}

BusChoice choose_bus(const std::string& option, TimeMode time, const std::string& unavailable) {
  if (option == "sim") return {"sim", "the built-in bus (--bus sim)"};
  if (option.rfind("socketcan:", 0) == 0 && option.size() > 10) {
    return {option, "as asked (--bus " + option + ")"};
  }
  if (option != "auto") {
    throw std::invalid_argument(fmt::format(
        "--bus {}: expected auto, sim or socketcan:IFACE (e.g. socketcan:vcan0)", option));
  }
  if (time == TimeMode::kVirtual) return {"sim", "virtual time runs on the built-in bus"};
  if (unavailable.empty()) {
    return {std::string("socketcan:") + kAutoInterface,
            fmt::format("{} is there (SocketCAN)", kAutoInterface)};
  }
  return {"sim", unavailable + ": the built-in bus instead"};
}

}  // namespace zenith::bench
