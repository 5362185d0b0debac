// A real-time run counts only when the machine itself kept time: its OS floor says whether a
// failure may be the machine's (then the campaign runs the case again).
#include "bench/app/campaign.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace zenith::bench {
namespace {

using ::testing::HasSubstr;

TEST(Campaign, AFloorBeyondAMillisecondIsAStall) {
  CaseOutcome r;
  EXPECT_EQ(stalled_floor(r), "") << "no floor measured (virtual time, os_floor: false)";
  r.os_floor = OsFloor{};
  r.os_floor->max_us = 999;
  EXPECT_EQ(stalled_floor(r), "");
  r.os_floor->max_us = kCleanFloorMaxUs;
  EXPECT_EQ(stalled_floor(r), "") << "at the tolerance still counts";
  r.os_floor->max_us = 14077;
  EXPECT_THAT(stalled_floor(r), HasSubstr("cyclictest max 14.1 ms on the controller's CPUs"));
}

}  // namespace
}  // namespace zenith::bench
