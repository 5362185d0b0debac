// Support for the SocketCAN tests: which vcan interface, whether the tests can run here (and
// why not), and a signal source to exercise the EINTR paths.
//
// The tests run on the interface in ZENITH_VCAN (default vcan0). Without CAN in the kernel or
// without the interface they skip with the reason; with ZENITH_REQUIRE_VCAN=1 (the VM runs)
// they fail instead, so that a broken set-up cannot pass as skipped.
//
// ctest runs tests in parallel, each in its own process, all on the same interface: every test
// uses its own range of identifiers (low 11 bits) and kernel filters on it from the moment its
// buses open, so that one test's frames never reach another's buses. (Two instances of the
// same test at once, e.g. two --gtest_repeat runs side by side, do collide.)
#pragma once

#include <gtest/gtest.h>

#include <csignal>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>

#include "can_frames/socketcan/socketcan_bus.hpp"

namespace zenith::can::vcan_test {

std::string interface_name();

/// "" when SocketCAN tests can run, else why not ("kernel has no CAN support: Address family
/// not supported by protocol", "no interface vcan0 (...)", "vcan0 is down ...").
std::string unavailable_reason();

bool required();

/// Opens a bus on the test interface, receiving only ids matching (id & mask) == (base & mask).
std::unique_ptr<SocketCanBus> open_filtered(std::uint32_t base, std::uint32_t mask,
                                            BusOptions options = {});

/// receive() with a deadline `timeout_ns` from now.
BusStatus receive_within(Bus& bus, TimedFrame& out, std::int64_t timeout_ns);

CanFrame frame(std::uint32_t id, std::uint8_t flags, std::initializer_list<std::uint8_t> bytes);

/// A fixture whose SetUp skips (or fails, if required) when the interface is unusable.
class VcanTest : public ::testing::Test {
 protected:
  void SetUp() override;
};

/// Delivers SIGALRM every `period_ns` (handler without SA_RESTART) while it lives, so that
/// blocking calls return EINTR.
class PeriodicSignal {
 public:
  explicit PeriodicSignal(std::int64_t period_ns);
  ~PeriodicSignal();
  PeriodicSignal(const PeriodicSignal&) = delete;
  PeriodicSignal& operator=(const PeriodicSignal&) = delete;
  static int delivered();

 private:
  struct sigaction previous_ {};
};

}  // namespace zenith::can::vcan_test
