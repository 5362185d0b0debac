// Opening errors and the support probe: these run on any kernel. Where a check needs the other
// kind of kernel (with or without AF_CAN) it skips with the reason, so that on every machine
// one of the two open-error tests runs.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "can_frames/socketcan/socketcan_bus.hpp"
#include "can_frames/socketcan/socketcan_support.hpp"

namespace zenith::can {
namespace {

std::string open_error(std::string_view iface) {
  try {
    open_socketcan(iface);
  } catch (const BusError& e) {
    return e.what();
  }
  ADD_FAILURE() << "open_socketcan(" << iface << ") did not throw";
  return "";
}

TEST(SocketCanSupport, ProbeAgreesWithTheKernel) {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  const int e = errno;
  const SocketCanSupport support = probe_socketcan();
  EXPECT_EQ(support.available, fd >= 0);
  if (fd >= 0) {
    close(fd);
    EXPECT_EQ(support.error_number, 0);
    EXPECT_EQ(support.reason, "");
  } else {
    EXPECT_EQ(support.error_number, e);
    EXPECT_EQ(support.reason, std::strerror(e));
  }
}

TEST(SocketCanSupport, InterfaceExists) {
  EXPECT_TRUE(interface_exists("lo"));
  EXPECT_FALSE(interface_exists("zenith-none0"));
  EXPECT_FALSE(interface_exists(""));
  EXPECT_FALSE(interface_exists("a-name-longer-than-ifnamsiz"));
}

TEST(OpenSocketCan, WithoutCanInTheKernelSaysSoAndWhatToDo) {
  const SocketCanSupport support = probe_socketcan();
  if (support.available) GTEST_SKIP() << "this kernel has CAN support";
  EXPECT_EQ(open_error("vcan0"),
            "socketcan:vcan0: this kernel has no CAN support (socket(AF_CAN) failed: " +
                support.reason + "); use the built-in bus (sim:PATH) or run under tools/vcan-vm");
  // The missing kernel support is the cause to report, even for a missing interface.
  EXPECT_EQ(open_error("can7"),
            "socketcan:can7: this kernel has no CAN support (socket(AF_CAN) failed: " +
                support.reason + "); use the built-in bus (sim:PATH) or run under tools/vcan-vm");
}

TEST(OpenSocketCan, MissingInterfaceIsNamed) {
  const SocketCanSupport support = probe_socketcan();
  if (!support.available) {
    GTEST_SKIP() << "kernel has no CAN support: " << support.reason
                 << " (open_socketcan reports that instead)";
  }
  if (interface_exists("can7")) GTEST_SKIP() << "this machine has a can7";
  EXPECT_EQ(open_error("can7"), "socketcan:can7: no such interface");
  EXPECT_EQ(open_error("vcan77"),
            "socketcan:vcan77: no such interface (create it: sudo ip link add dev vcan77 type "
            "vcan && sudo ip link set up vcan77)");
}

TEST(OpenSocketCan, NonCanInterfaceIsRefused) {
  const SocketCanSupport support = probe_socketcan();
  if (!support.available) GTEST_SKIP() << "kernel has no CAN support: " << support.reason;
  EXPECT_EQ(open_error("lo"), "socketcan:lo: not a CAN interface");
}

TEST(OpenSocketCan, InvalidNamesAreRefusedBeforeAnySocket) {
  for (const char* name : {"", "a/b", "vcan 0", "sixteen-chars-xx", "can0:1"}) {
    EXPECT_EQ(open_error(name), std::string("socketcan:") + name +
                                    ": invalid interface name (1 to 15 characters, no '/', ':' "
                                    "or blanks)");
  }
}

}  // namespace
}  // namespace zenith::can
