// Heartbeat producer (0x1017): exact instants, changes by SDO at once, the stop hook, drift.
#include <gtest/gtest.h>

#include "plant/canopen/test/scripted_master.hpp"

namespace zenith::plant::canopen {
namespace {

using testing::kMs;
using testing::ScriptedMaster;

std::vector<std::int64_t> instants(const std::vector<EmittedFrame>& frames, std::uint32_t id) {
  std::vector<std::int64_t> v;
  for (const EmittedFrame& e : frames) {
    if (e.frame.id == id) v.push_back(e.due_ns);
  }
  return v;
}

TEST(Heartbeat, EveryPeriodAfterTheBootUp) {
  SlaveNode node(SlaveConfig{0x05, 0, {}, 100, 0.0});
  ScriptedMaster master(node);
  const std::int64_t t0 = 3 * kMs + 17;
  master.power_on(t0);
  EXPECT_EQ(node.next_deadline_ns(), t0 + 100 * kMs);
  const auto frames = master.run_until(t0 + 500 * kMs);
  const std::vector<std::int64_t> expected{t0 + 100 * kMs, t0 + 200 * kMs, t0 + 300 * kMs,
                                           t0 + 400 * kMs, t0 + 500 * kMs};
  EXPECT_EQ(instants(frames, 0x705), expected);
  for (const EmittedFrame& e : frames) {
    EXPECT_EQ(e.frame.len, 1);
    EXPECT_EQ(e.frame.data[0], 127);
  }
}

TEST(Heartbeat, AdvanceEmitsOnlyWhatIsDue) {
  SlaveNode node(SlaveConfig{0x05, 0, {}, 100, 0.0});
  ScriptedMaster master(node);
  master.power_on(0);
  master.advance(100 * kMs - 1);
  EXPECT_TRUE(master.out.empty());
  master.advance(350 * kMs);  // late: every missed heartbeat, each at its own instant
  ASSERT_EQ(master.out.size(), 3u);
  EXPECT_EQ(master.out[0].due_ns, 100 * kMs);
  EXPECT_EQ(master.out[2].due_ns, 300 * kMs);
  EXPECT_EQ(node.next_deadline_ns(), 400 * kMs);
}

TEST(Heartbeat, ProducerTimeWrittenBySdoTakesEffectAtOnce) {
  SlaveNode node(SlaveConfig{0x05, 0, {}, 100, 0.0});
  ScriptedMaster master(node);
  master.power_on(0);
  master.run_until(200 * kMs);
  ASSERT_TRUE(testing::is_download_ok(master.write(0x1017, 0, 40, 2, 250 * kMs)));
  EXPECT_EQ(node.next_deadline_ns(), 290 * kMs);
  const auto frames = master.run_until(380 * kMs);
  EXPECT_EQ(instants(frames, 0x705), (std::vector<std::int64_t>{290 * kMs, 330 * kMs, 370 * kMs}));
  ASSERT_TRUE(testing::is_download_ok(master.write(0x1017, 0, 0, 2, 390 * kMs)));
  EXPECT_EQ(node.next_deadline_ns(), kNever);
  EXPECT_TRUE(testing::is_upload(master.read(0x1017, 0, 391 * kMs), 0, 2));
  ASSERT_TRUE(testing::is_download_ok(master.write(0x1017, 0, 10, 2, 400 * kMs)));
  EXPECT_EQ(node.next_deadline_ns(), 410 * kMs);
}

TEST(Heartbeat, StopHookMutesHeartbeatsOnTheirSchedule) {
  SlaveNode node(SlaveConfig{0x05, 0, {}, 100, 0.0});
  ScriptedMaster master(node);
  master.power_on(0);
  node.set_heartbeat_stopped(true);
  EXPECT_TRUE(master.run_until(300 * kMs).empty());
  node.set_heartbeat_stopped(false);
  const auto frames = master.run_until(500 * kMs);
  EXPECT_EQ(instants(frames, 0x705), (std::vector<std::int64_t>{400 * kMs, 500 * kMs}));
  // The boot-up message is not a heartbeat: a reset still announces itself.
  node.set_heartbeat_stopped(true);
  master.nmt(can::NmtCommand::kResetCommunication, 510 * kMs);
  ASSERT_EQ(master.out.size(), 1u);
  EXPECT_EQ(master.out[0].frame.data[0], 0);
}

TEST(Heartbeat, FollowsTheNodesDriftingClock) {
  SlaveNode node(SlaveConfig{0x05, 0, {}, 100, 100.0});  // +100 ppm: 100 ms = 100.01 ms
  ScriptedMaster master(node);
  master.power_on(0);
  const auto frames = master.run_until(1000 * kMs + 100'000);
  const auto got = instants(frames, 0x705);
  ASSERT_EQ(got.size(), 10u);
  for (std::size_t k = 1; k <= got.size(); ++k) {
    EXPECT_EQ(got[k - 1], static_cast<std::int64_t>(k) * 100'010'000) << k;
  }
}

}  // namespace
}  // namespace zenith::plant::canopen
