// Cutting the controller's output into SYNC cycles.
#include "bench/replay/cycles.hpp"

#include <gtest/gtest.h>

#include "bench/replay/test/replay_test_util.hpp"

namespace zenith::bench::replay {
namespace {

using test::kCycleNs;
using test::kLogStartNs;
using test::LogText;

ControllerOutput cycles_of(const LogText& text, const can::NodeMap& nodes = {}) {
  return controller_cycles(load_log(text.write(test::test_dir() / "run.log")).frames, nodes);
}

TEST(ControllerCycles, OneCyclePerSyncWithEachDrivesFirstTarget) {
  const ControllerOutput out = cycles_of(test::synthetic_run(3));
  ASSERT_EQ(out.cycles.size(), 3u);
  EXPECT_TRUE(out.bad_frames.empty());
  EXPECT_EQ(out.outputs_before_first_sync, 0u);
  EXPECT_EQ(out.repeated_outputs, 0u);
  for (std::size_t k = 0; k < 3; ++k) {
    const ControllerCycle& c = out.cycles[k];
    const auto ki = static_cast<std::int64_t>(k);
    EXPECT_EQ(c.sync_ns, 5'000'000 + ki * kCycleNs);  // the NMT start is 5 ms before
    EXPECT_EQ(c.sync_counter_or_none, k + 1);
    for (int leg = 1; leg <= 3; ++leg) {
      const auto& d = c.drives[static_cast<std::size_t>(leg - 1)];
      ASSERT_TRUE(d.has_value());
      EXPECT_EQ(d->controlword, 0x000F);
      EXPECT_EQ(d->target_pu, test::target_of(ki, leg));
      EXPECT_EQ(d->t_ns, c.sync_ns + 2'000'000 + leg * 1000);
    }
  }
}

TEST(ControllerCycles, ADriveWithoutOutputInACycleIsEmpty) {
  LogText text;
  text.frame(kLogStartNs, can::encode(can::Sync{1}));
  text.frame(kLogStartNs + 2'000'000, can::encode(can::DriveCommand{1, 0x0F, 10}));
  text.frame(kLogStartNs + 2'001'000, can::encode(can::DriveCommand{3, 0x0F, 30}));
  text.frame(kLogStartNs + kCycleNs, can::encode(can::Sync{2}));
  text.frame(kLogStartNs + kCycleNs + 2'000'000, can::encode(can::DriveCommand{2, 0x07, 20}));
  const ControllerOutput out = cycles_of(text);
  ASSERT_EQ(out.cycles.size(), 2u);
  EXPECT_TRUE(out.cycles[0].drives[0].has_value());
  EXPECT_FALSE(out.cycles[0].drives[1].has_value());
  EXPECT_EQ(out.cycles[0].drives[2]->target_pu, 30);
  EXPECT_FALSE(out.cycles[1].drives[0].has_value());
  EXPECT_EQ(out.cycles[1].drives[1]->controlword, 0x07);
  EXPECT_FALSE(out.cycles[1].drives[2].has_value());
}

TEST(ControllerCycles, FramesThatDoNotDecodeAreListedNotDropped) {
  LogText text;
  text.frame(kLogStartNs, can::encode(can::Sync{1}));                                // line 1
  text.line("(1700000000.001000) zenith0 202#0F000000");                             // 2: 4 bytes
  text.frame(kLogStartNs + 2'000'000, can::encode(can::DriveCommand{2, 0x0F, 20}));  // 3
  text.line("(1700000000.005000) zenith0 080#00");                                   // 4: counter 0
  text.line("(1700000000.006000) zenith0 201#R6");                                   // 5: RTR
  text.frame(kLogStartNs + kCycleNs, can::encode(can::Sync{2}));                     // 6
  const ControllerOutput out = cycles_of(text);

  ASSERT_EQ(out.cycles.size(), 2u);                   // the bad SYNC starts no cycle
  EXPECT_EQ(out.cycles[0].drives[1]->target_pu, 20);  // the good RPDO after the bad one counts
  ASSERT_EQ(out.bad_frames.size(), 3u);
  EXPECT_EQ(out.bad_frames[0].t_ns, 1'000'000);
  EXPECT_EQ(out.bad_frames[0].id, 0x202u);
  EXPECT_EQ(out.bad_frames[0].result.status, can::DecodeStatus::kWrongLength);
  EXPECT_EQ(out.bad_frames[0].line_number, 2u);
  EXPECT_EQ(out.bad_frames[1].id, 0x080u);
  EXPECT_EQ(out.bad_frames[1].result.status, can::DecodeStatus::kBadValue);
  EXPECT_EQ(out.bad_frames[1].result.byte, 0);
  EXPECT_EQ(out.bad_frames[1].line_number, 4u);
  EXPECT_EQ(out.bad_frames[2].id, 0x201u);
  EXPECT_EQ(out.bad_frames[2].result.status, can::DecodeStatus::kUnsupported);
}

TEST(ControllerCycles, OnlyTheFirstOutputPerDriveAndCycleCountsTheRestAreCounted) {
  LogText text;
  text.frame(kLogStartNs - 1000, can::encode(can::DriveCommand{1, 0x0F, 1}));  // before SYNC 0
  text.frame(kLogStartNs, can::encode(can::Sync{}));                           // no counter
  text.frame(kLogStartNs + 1000, can::encode(can::DriveCommand{1, 0x0F, 10}));
  text.frame(kLogStartNs + 2000, can::encode(can::DriveCommand{1, 0x0F, 11}));
  const ControllerOutput out = cycles_of(text);
  ASSERT_EQ(out.cycles.size(), 1u);
  EXPECT_EQ(out.cycles[0].sync_counter_or_none, 0);
  EXPECT_EQ(out.cycles[0].drives[0]->target_pu, 10);
  EXPECT_EQ(out.outputs_before_first_sync, 1u);
  EXPECT_EQ(out.repeated_outputs, 1u);
}

TEST(ControllerCycles, DrivesAreFoundThroughTheNodeMap) {
  LogText text;
  text.frame(kLogStartNs, can::encode(can::Sync{1}));
  text.frame(kLogStartNs + 1000, can::encode(can::DriveCommand{7, 0x0F, 70}));  // leg 1 here
  text.frame(kLogStartNs + 2000, can::encode(can::DriveCommand{1, 0x0F, 10}));  // not a drive
  can::NodeMap nodes;
  nodes.drive_nodes = {7, 8, 9};
  const ControllerOutput out = cycles_of(text, nodes);
  ASSERT_EQ(out.cycles.size(), 1u);
  EXPECT_EQ(out.cycles[0].drives[0]->target_pu, 70);
  EXPECT_FALSE(out.cycles[0].drives[1].has_value());
  EXPECT_TRUE(out.bad_frames.empty());
}

TEST(ControllerCycles, NoSyncNoCycle) {
  EXPECT_TRUE(controller_cycles(std::vector<LoggedFrame>{}).cycles.empty());
}

}  // namespace
}  // namespace zenith::bench::replay
