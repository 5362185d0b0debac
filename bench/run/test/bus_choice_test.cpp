#include "bench/run/bus_choice.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace zenith::bench {
namespace {

TEST(BusChoice, AutoTakesVcanForRealTimeWhereTheKernelHasIt) {
  EXPECT_EQ(choose_bus("auto", TimeMode::kRealtime, "").bus, "socketcan:vcan0");
  const BusChoice none = choose_bus("auto", TimeMode::kRealtime, "no CAN in this kernel");
  EXPECT_EQ(none.bus, "sim");
  EXPECT_NE(none.reason.find("no CAN in this kernel"), std::string::npos) << none.reason;
}

TEST(BusChoice, VirtualTimeAlwaysRunsOnTheBuiltInBus) {
  EXPECT_EQ(choose_bus("auto", TimeMode::kVirtual, "").bus, "sim");
}

TEST(BusChoice, ExplicitChoicesAndBadOnes) {
  EXPECT_EQ(choose_bus("sim", TimeMode::kRealtime).bus, "sim");
  EXPECT_EQ(choose_bus("socketcan:can1", TimeMode::kRealtime).bus, "socketcan:can1");
  EXPECT_THROW(choose_bus("vcan0", TimeMode::kRealtime), std::invalid_argument);
  EXPECT_THROW(choose_bus("socketcan:", TimeMode::kRealtime), std::invalid_argument);
}

TEST(BusChoice, TheKernelIsAskedForReal) {
  // This machine's kernel may or may not have CAN; either way the answer is consistent.
  const std::string why = socketcan_unavailable("zenith-no-such-if");
  EXPECT_FALSE(why.empty());
}

}  // namespace
}  // namespace zenith::bench
