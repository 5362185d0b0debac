// PdoInput (decoding, counting, missing cycles) and the RPDO / SYNC encoders.
#include <gtest/gtest.h>

#include "can_frames/frames/pdo.hpp"
#include "controller/canopen/pdo_input.hpp"
#include "controller/canopen/pdo_output.hpp"

namespace zenith::ctl::canopen {
namespace {

constexpr std::int64_t kMs = 1'000'000;

struct Pdo : ::testing::Test {
  NodeSlots slots{can::kDefaultNodeMap};
  EventLog events;
  PdoInput in{slots, events, 3};
  PdoVerdict feed(const can::CanFrame& f, std::int64_t t = 0) { return in.on_frame({f, t}); }
};

TEST_F(Pdo, SamplesLandInTheirSlotsWithTimestampAndCount) {
  EXPECT_EQ(feed(can::encode(can::EncoderPosition{0x12, 40000}), 5 * kMs), PdoVerdict::kAccepted);
  EXPECT_EQ(feed(can::encode(can::DriveStatus{3, 0x1237, -77}), 6 * kMs), PdoVerdict::kAccepted);
  EXPECT_EQ(feed(can::encode(can::DriveVelocity{1, -5, 9}), 7 * kMs), PdoVerdict::kAccepted);
  EXPECT_EQ(in.encoder(1).position_counts, 40000u);
  EXPECT_EQ(in.encoder(1).clock.t_ns, 5 * kMs);
  EXPECT_EQ(in.encoder(1).clock.count, 1u);
  EXPECT_EQ(in.drive_status(2).statusword, 0x1237);
  EXPECT_EQ(in.drive_status(2).position_actual_pu, -77);
  EXPECT_EQ(in.drive_velocity(0).velocity_actual_pu_s, -5);
  EXPECT_EQ(in.drive_velocity(0).following_error_pu, 9);
  EXPECT_EQ(in.encoder(0).clock.count, 0u);
  EXPECT_EQ(in.counters().accepted, 3u);
}

TEST_F(Pdo, WrongLengthUnknownNodeAndUnmappedAreCountedAndTouchNothing) {
  can::CanFrame f = can::encode(can::EncoderPosition{0x11, 1});
  f.len = 3;
  EXPECT_EQ(feed(f), PdoVerdict::kWrongLength);
  f = can::encode(can::DriveStatus{1, 0x1237, 5});
  f.len = 8;
  EXPECT_EQ(feed(f), PdoVerdict::kWrongLength);
  EXPECT_EQ(feed(can::encode(can::DriveStatus{0x20, 0x1237, 5})), PdoVerdict::kUnknownNode);
  can::CanFrame tpdo2_of_encoder;
  tpdo2_of_encoder.id = 0x291;
  tpdo2_of_encoder.len = 8;
  EXPECT_EQ(feed(tpdo2_of_encoder), PdoVerdict::kUnmapped);
  can::CanFrame tpdo3;
  tpdo3.id = 0x381;
  EXPECT_EQ(feed(tpdo3), PdoVerdict::kUnmapped);
  can::CanFrame rtr = can::encode(can::EncoderPosition{0x11, 1});
  rtr.flags = can::kFlagRtr;
  EXPECT_EQ(feed(rtr), PdoVerdict::kRemote);
  EXPECT_EQ(feed(can::encode(can::DriveCommand{1, 0xF, 0})), PdoVerdict::kNotPdo);
  EXPECT_EQ(in.counters().wrong_length, 2u);
  EXPECT_EQ(in.counters().unknown_node, 1u);
  EXPECT_EQ(in.counters().unmapped, 2u);
  EXPECT_EQ(in.counters().remote, 1u);
  EXPECT_EQ(in.counters().accepted, 0u);
  EXPECT_EQ(in.encoder(0).clock.count, 0u);
  EXPECT_EQ(in.drive_status(0).clock.count, 0u);
}

TEST_F(Pdo, MissingCyclesAndTheirEvents) {
  feed(can::encode(can::EncoderPosition{0x11, 1}), kMs);
  in.end_cycle(10 * kMs, true);
  EXPECT_EQ(in.encoder(0).clock.missing_cycles, 0u);
  EXPECT_EQ(in.encoder(0).clock.in_last_cycle, 1u);
  in.end_cycle(20 * kMs, true);
  in.end_cycle(30 * kMs, true);
  EXPECT_EQ(in.encoder(0).clock.missing_cycles, 2u);
  EXPECT_TRUE(events.empty() || events[0].node != 0x11);
  in.end_cycle(40 * kMs, true);
  EXPECT_EQ(in.encoder(0).clock.missing_cycles, 3u);
  int missing_for_enc1 = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (events[i].kind == EventKind::kPdoMissing && events[i].node == 0x11) ++missing_for_enc1;
  }
  EXPECT_EQ(missing_for_enc1, 1);
  in.end_cycle(50 * kMs, true);
  feed(can::encode(can::EncoderPosition{0x11, 2}), 55 * kMs);
  feed(can::encode(can::EncoderPosition{0x11, 3}), 56 * kMs);
  in.end_cycle(60 * kMs, true);
  EXPECT_EQ(in.encoder(0).clock.missing_cycles, 0u);
  EXPECT_EQ(in.encoder(0).clock.in_last_cycle, 2u) << "two samples in one cycle (drifting clock)";
  EXPECT_EQ(events[events.size() - 1].kind, EventKind::kPdoResumed);
  EXPECT_EQ(events[events.size() - 1].code, 4u);
}

TEST_F(Pdo, NoMissingEventsWhenNotExpected) {
  for (int i = 0; i < 10; ++i) in.end_cycle(i * 10 * kMs, false);
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(in.drive_status(1).clock.missing_cycles, 10u);
}

TEST_F(Pdo, OutOfOrderTimestampsAreCounted) {
  feed(can::encode(can::DriveStatus{1, 0x1237, 5}), 10 * kMs);
  feed(can::encode(can::DriveStatus{1, 0x1237, 6}), 9 * kMs);
  EXPECT_EQ(in.counters().out_of_order, 1u);
  EXPECT_EQ(in.drive_status(0).position_actual_pu, 6);
}

TEST(PdoOutput, DriveRpdoBytes) {
  const can::CanFrame f = encode_drive_rpdo(2, 0x000F, -2);
  EXPECT_EQ(f.id, 0x202u);
  EXPECT_EQ(f.len, 6);
  const std::array<std::uint8_t, 6> bytes{0x0F, 0x00, 0xFE, 0xFF, 0xFF, 0xFF};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(f.data[i], bytes[i]) << i;
}

TEST(PdoOutput, SyncCounterWrapsAtTheOverflow) {
  SyncProducer sync(3);
  std::vector<int> counters;
  for (int i = 0; i < 7; ++i) {
    const can::CanFrame f = sync.next();
    EXPECT_EQ(f.id, 0x080u);
    ASSERT_EQ(f.len, 1);
    counters.push_back(f.data[0]);
  }
  EXPECT_EQ(counters, (std::vector<int>{1, 2, 3, 1, 2, 3, 1}));
  sync.restart();
  EXPECT_EQ(sync.next().data[0], 1);
  EXPECT_EQ(sync.sent(), 8u);

  SyncProducer none(0);
  EXPECT_EQ(none.next().len, 0);
  EXPECT_EQ(none.last_counter(), 0);
  SyncProducer full;
  for (int i = 0; i < 240; ++i) full.next();
  EXPECT_EQ(full.last_counter(), 240);
  EXPECT_EQ(full.next().data[0], 1);
  EXPECT_FALSE(SyncProducer::valid_overflow(1));
  EXPECT_FALSE(SyncProducer::valid_overflow(241));
  EXPECT_TRUE(SyncProducer::valid_overflow(2));
}

}  // namespace
}  // namespace zenith::ctl::canopen
