// The tracking receiver beside the network: NMT bring-up, TPDO decode, bad frames, loss.
#include "controller/canopen/receiver_link.hpp"

#include <gtest/gtest.h>

#include "can_frames/frames/nmt.hpp"
#include "can_frames/frames/pdo.hpp"
#include "controller/canopen/canopen_master.hpp"

namespace zenith::ctl::canopen {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::uint8_t kNode = 0x21;

can::TimedFrame at(std::int64_t t_ns, const can::CanFrame& f) { return {f, t_ns}; }

can::CanFrame level(std::int16_t centi_dbm, bool locked, std::uint8_t counter) {
  can::ReceiverLevel l;
  l.node = kNode;
  l.level_centi_dbm = centi_dbm;
  l.cn0_centi_dbhz = 6012;
  l.locked = l.level_valid = locked;
  l.counter = counter;
  return can::encode(l);
}

struct Link : ::testing::Test {
  EventLog events;
  ArrayFrameOutput<8> out;
  ReceiverLink link{{.expected = true, .lost_timeout_ns = 200 * kMs}, kNode, events};
};

TEST_F(Link, ResetAtStartThenStartedOnItsBootUp) {
  link.start(0, out);
  ASSERT_EQ(out.size(), 1u);
  can::NmtFrame nmt;
  ASSERT_TRUE(can::decode(out[0], nmt).ok());
  EXPECT_EQ(nmt, (can::NmtFrame{can::NmtCommand::kResetCommunication, kNode}));
  out.clear();
  EXPECT_TRUE(
      link.on_frame(at(5 * kMs, can::encode(can::Heartbeat{kNode, can::NmtState::kBootUp})), out));
  ASSERT_EQ(out.size(), 1u);
  ASSERT_TRUE(can::decode(out[0], nmt).ok());
  EXPECT_EQ(nmt, (can::NmtFrame{can::NmtCommand::kStart, kNode}));
  EXPECT_EQ(link.counters().boot_ups, 1u);
  out.clear();
  link.on_frame(at(6 * kMs, can::encode(can::Heartbeat{kNode, can::NmtState::kOperational})), out);
  EXPECT_EQ(out.size(), 0u) << "operational: nothing to do";
}

TEST_F(Link, DecodesItsTpdoAndCountsBadFrames) {
  link.start(0, out);
  EXPECT_TRUE(link.on_frame(at(10 * kMs, level(-6543, true, 7)), out));
  const ReceiverSample& s = link.sample();
  EXPECT_EQ(s.received_ns, 10 * kMs);
  EXPECT_DOUBLE_EQ(s.level_dbm, -65.43);
  EXPECT_DOUBLE_EQ(s.cn0_dbhz, 60.12);
  EXPECT_TRUE(s.locked);
  EXPECT_TRUE(s.level_valid);
  EXPECT_FALSE(s.interference);
  EXPECT_EQ(s.counter, 7);
  EXPECT_EQ(s.count, 1u);
  EXPECT_TRUE(link.alive());
  can::CanFrame shortened = level(-100, true, 8);
  shortened.len = 5;
  EXPECT_TRUE(link.on_frame(at(20 * kMs, shortened), out)) << "its id: taken, and counted";
  EXPECT_EQ(link.counters().bad_frames, 1u);
  EXPECT_EQ(link.sample().received_ns, 10 * kMs) << "the bad frame changed nothing";
  EXPECT_FALSE(link.on_frame(at(20 * kMs, can::encode(can::EncoderPosition{0x11, 5})), out));
}

TEST_F(Link, LostWithoutTpdosThenResumed) {
  link.start(0, out);
  link.cycle(200 * kMs);
  EXPECT_TRUE(events.size() == 1u && events[0].kind == EventKind::kResetCommunication);
  link.cycle(201 * kMs);
  ASSERT_EQ(events.size(), 2u) << "none came after the start";
  EXPECT_EQ(events[1].kind, EventKind::kReceiverLost);
  EXPECT_EQ(events[1].code, 200u);
  link.on_frame(at(300 * kMs, level(-6000, true, 1)), out);
  EXPECT_TRUE(link.alive());
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[2].kind, EventKind::kReceiverResumed);
  link.cycle(500 * kMs);
  EXPECT_TRUE(link.alive());
  link.cycle(501 * kMs);
  EXPECT_FALSE(link.alive());
  link.cycle(900 * kMs);
  EXPECT_EQ(link.counters().losses, 2u) << "once per loss";
}

TEST(ReceiverInMaster, NotExpectedItsFramesAreUnknownIds) {
  for (bool expected : {false, true}) {
    MasterConfig c;
    c.receiver.expected = expected;
    CanopenMaster master(c);
    ArrayFrameOutput<64> out;
    master.start(0, out);
    std::size_t to_receiver = 0;
    for (const can::CanFrame& f : out) {
      can::NmtFrame nmt;
      to_receiver += can::decode(f, nmt).ok() && nmt.node == kNode;
    }
    EXPECT_EQ(to_receiver, expected ? 1u : 0u);
    master.on_frame(at(kMs, level(-6000, true, 1)), out);
    EXPECT_EQ(master.counters().rx_unknown_id, expected ? 0u : 1u);
    EXPECT_EQ(master.receiver().sample().count, expected ? 1u : 0u);
  }
}

}  // namespace
}  // namespace zenith::ctl::canopen
