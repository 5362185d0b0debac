// HeartbeatMonitor and EmcyMonitor alone.
#include <gtest/gtest.h>

#include "controller/canopen/emcy_monitor.hpp"
#include "controller/canopen/heartbeat_monitor.hpp"

namespace zenith::ctl::canopen {
namespace {

constexpr std::int64_t kMs = 1'000'000;
using can::NmtState;

struct Monitors : ::testing::Test {
  NodeSlots slots{can::kDefaultNodeMap};
  EventLog events;
  HeartbeatMonitor hb{slots, events};
  EmcyMonitor emcy{slots, events};
};

TEST_F(Monitors, UnarmedNodesAreNeverLost) {
  hb.check(10'000 * kMs);
  EXPECT_TRUE(events.empty());
  EXPECT_FALSE(hb.status(0).monitored);
}

TEST_F(Monitors, LostWhenSilentLongerThanTheTimeout) {
  hb.arm(encoder_slot(0), 300 * kMs, 0);
  hb.check(300 * kMs);
  EXPECT_FALSE(hb.status(encoder_slot(0)).lost) << "exactly the timeout is still in time";
  hb.on_heartbeat(encoder_slot(0), NmtState::kPreOperational, 250 * kMs);
  hb.check(550 * kMs);
  EXPECT_FALSE(hb.status(encoder_slot(0)).lost);
  hb.check(550 * kMs + 1);
  EXPECT_TRUE(hb.status(encoder_slot(0)).lost);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, EventKind::kHeartbeatLost);
  EXPECT_EQ(events[0].node, 0x11);
  EXPECT_EQ(events[0].code, 300u);
  EXPECT_EQ(events[0].detail, 250 * kMs);
  hb.check(900 * kMs);
  EXPECT_EQ(events.size(), 1u) << "once per loss";
  hb.on_heartbeat(encoder_slot(0), NmtState::kOperational, 910 * kMs);
  EXPECT_FALSE(hb.status(encoder_slot(0)).lost);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].kind, EventKind::kHeartbeatResumed);
  EXPECT_EQ(events[1].code, 5u);
}

TEST_F(Monitors, BootUpIsReportedAndMeansPreOperational) {
  EXPECT_TRUE(hb.on_heartbeat(drive_slot(2), NmtState::kBootUp, kMs));
  EXPECT_FALSE(hb.on_heartbeat(drive_slot(2), NmtState::kStopped, 2 * kMs));
  EXPECT_EQ(hb.status(drive_slot(2)).boot_ups, 1u);
  EXPECT_EQ(hb.status(drive_slot(2)).heartbeats, 2u);
  EXPECT_EQ(hb.status(drive_slot(2)).state, NmtState::kStopped);
  hb.on_heartbeat(drive_slot(2), NmtState::kBootUp, 3 * kMs);
  EXPECT_EQ(hb.status(drive_slot(2)).state, NmtState::kPreOperational);
}

TEST_F(Monitors, ALateStampedHeartbeatDoesNotMoveTimeBack) {
  hb.arm(0, 100 * kMs, 0);
  hb.on_heartbeat(0, NmtState::kOperational, 90 * kMs);
  hb.on_heartbeat(0, NmtState::kOperational, 50 * kMs);
  EXPECT_EQ(hb.status(0).last_ns, 90 * kMs);
}

TEST_F(Monitors, DisarmedNodeIsForgivenAndResetForgetsAll) {
  hb.arm(1, 100 * kMs, 0);
  hb.check(200 * kMs);
  EXPECT_TRUE(hb.status(1).lost);
  hb.disarm(1);
  EXPECT_FALSE(hb.status(1).lost);
  hb.reset();
  EXPECT_EQ(hb.status(1).heartbeats, 0u);
  EXPECT_FALSE(hb.status(1).monitored);
}

TEST_F(Monitors, EmcyKeepsTheLatestErrorAndRecognisesTheReset) {
  can::Emergency e;
  e.node = 2;
  e.error_code = 0x2310;
  e.error_register = 0x03;
  e.manufacturer_data = {9, 8, 7, 6, 5};
  emcy.on_emcy(drive_slot(1), e, 5 * kMs);
  e.error_code = 0x8611;
  e.error_register = 0x01;
  emcy.on_emcy(drive_slot(1), e, 6 * kMs);
  const EmcyStatus& s = emcy.status(drive_slot(1));
  EXPECT_TRUE(s.error_active);
  EXPECT_EQ(s.error_code, 0x8611);
  EXPECT_EQ(s.error_register, 0x01);
  EXPECT_EQ(s.errors, 2u);
  EXPECT_EQ(s.t_ns, 6 * kMs);
  e.error_code = 0x0000;
  e.error_register = 0;
  e.manufacturer_data = {};
  emcy.on_emcy(drive_slot(1), e, 7 * kMs);
  EXPECT_FALSE(s.error_active);
  EXPECT_EQ(s.error_code, 0);
  EXPECT_EQ(s.last_error, 0x8611);
  EXPECT_EQ(s.resets, 1u);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].kind, EventKind::kEmcyError);
  EXPECT_EQ(events[0].code, 0x2310u);
  EXPECT_EQ(events[0].detail, 0x03);
  EXPECT_EQ(events[2].kind, EventKind::kEmcyReset);
  EXPECT_FALSE(emcy.status(drive_slot(0)).error_active) << "per node";
}

TEST(EventLog, KeepsTheNewestAndCountsTheOverwritten) {
  EventLog log;
  for (std::size_t i = 0; i < EventLog::kCapacity + 5; ++i) {
    log.push(EventKind::kBootUp, 1, static_cast<std::int64_t>(i));
  }
  EXPECT_EQ(log.size(), EventLog::kCapacity);
  EXPECT_EQ(log.overwritten(), 5u);
  EXPECT_EQ(log.total(), EventLog::kCapacity + 5);
  EXPECT_EQ(log[0].t_ns, 5);
  Event e;
  ASSERT_TRUE(log.pop(e));
  EXPECT_EQ(e.t_ns, 5);
  EXPECT_EQ(log.size(), EventLog::kCapacity - 1);
  std::array<char, 96> buf{};
  const Event lost{EventKind::kHeartbeatLost, 0x12, 1'230'000'000, 300, 0};
  EXPECT_EQ(format_event(lost, "ENC2", buf),
            "ENC2 heartbeat_lost code=0x12C detail=0 at 1.230000000 s");
  for (int k = 0; k <= static_cast<int>(EventKind::kShutdownForced); ++k) {
    EXPECT_NE(to_string(static_cast<EventKind>(k)), "unknown") << k;
  }
}

}  // namespace
}  // namespace zenith::ctl::canopen
