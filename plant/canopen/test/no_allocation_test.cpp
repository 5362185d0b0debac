// Per-frame calls (on_frame, advance, the hooks) allocate nothing once the nodes are built.
#include <gtest/gtest.h>

#include "plant/canopen/drive_node.hpp"
#include "plant/canopen/encoder_node.hpp"
#include "plant/canopen/receiver_node.hpp"
#include "plant/canopen/test/scripted_master.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::plant::canopen {
namespace {

using testing::kMs;
using testing::make_frame;

struct RampSource final : EncoderSource {
  std::uint32_t position_counts(std::int64_t t_ns) noexcept override {
    return static_cast<std::uint32_t>(t_ns / 1000) & 0xFFFF;
  }
};

void deliver(SlaveNode& node, const can::CanFrame& f, std::int64_t t, FrameSink& out) {
  node.on_frame(can::TimedFrame{f, t}, out);
}

TEST(NoAllocation, EncoderAndDriveThroughAWholeSession) {
  RampSource source;
  EncoderConfig ec;
  ec.heartbeat_ms = 100;
  ec.clock_drift_ppm = 37.5;
  EncoderNode encoder(ec, source);
  DriveConfig dc;
  dc.heartbeat_ms = 100;
  dc.rpdo_timeout_ms = 30;
  dc.following_error_window_pu = 100;
  DriveNode drive(dc);
  static ArrayFrameSink<64> out;  // static: the sink's own array is not on the test's budget

  const long before = zenith::testing::allocation_count();
  std::size_t frames = 0;
  encoder.power_on(0, out);
  drive.power_on(0, out);
  for (SlaveNode* node : {static_cast<SlaveNode*>(&encoder), static_cast<SlaveNode*>(&drive)}) {
    const std::uint8_t id = node->node_id();
    const auto sdo = [&](std::initializer_list<std::uint8_t> bytes, std::int64_t t) {
      deliver(*node, make_frame(0x600u + id, bytes), t, out);
    };
    sdo({0x40, 0x00, 0x10, 0, 0, 0, 0, 0}, 1 * kMs);   // read 0x1000
    sdo({0x40, 0x00, 0x20, 0, 0, 0, 0, 0}, 1 * kMs);   // no such object
    sdo({0x2B, 0x17, 0x10, 0, 50, 0, 0, 0}, 1 * kMs);  // 0x1017 = 50
    sdo({0x23, 0x17, 0x10, 0, 50, 0, 0, 0}, 1 * kMs);  // length mismatch
    sdo({0xC0, 0, 0, 0, 0, 0, 0, 0}, 1 * kMs);         // block: abort
    deliver(*node, can::encode(can::NmtFrame{can::NmtCommand::kStart, 0}), 2 * kMs, out);
    frames += out.size();
    out.clear();
  }
  std::int32_t target = 0;
  for (int cycle = 1; cycle <= 300; ++cycle) {
    const std::int64_t t = cycle * 10 * kMs;
    encoder.advance(t, out);
    drive.advance(t, out);
    DriveFeedback fb;
    fb.position_actual_pu = target;
    fb.following_error_pu = cycle > 200 ? 1000 : 0;  // a following error fault late on
    fb.standstill = cycle % 50 == 0;
    drive.set_feedback(fb);
    deliver(drive, can::encode(can::Sync{static_cast<std::uint8_t>(cycle % 240 + 1)}), t, out);
    deliver(encoder, can::encode(can::Sync{}), t, out);
    std::uint16_t cw =
        cycle < 3 ? (cycle == 1 ? kCwShutdown : kCwSwitchOnCmd) : kCwEnableOperationCmd;
    if (cycle == 250) cw = kCwFaultResetCmd;
    if (cycle == 100) cw = kCwQuickStopCmd;
    if (cycle % 97 != 0) {  // now and then an RPDO goes missing: timeouts
      deliver(drive, can::encode(can::DriveCommand{drive.node_id(), cw, target += 10}), t + 1 * kMs,
              out);
    }
    if (cycle == 150) drive.inject_fault(0x2310, t + 2 * kMs, out, {1, 2, 3, 4, 5});
    if (cycle == 160) encoder.set_pdo_silent(true);
    if (cycle == 170) encoder.set_pdo_silent(false);
    if (cycle == 280) {
      deliver(encoder, can::encode(can::NmtFrame{can::NmtCommand::kResetNode, 0}), t, out);
      deliver(drive, can::encode(can::NmtFrame{can::NmtCommand::kResetCommunication, 0}), t, out);
    }
    frames += out.size();
    out.clear();
  }
  EXPECT_EQ(zenith::testing::allocation_count(), before);
  EXPECT_GT(frames, 900u);  // TPDOs, heartbeats, SDO answers and EMCYs: the session ran
  EXPECT_EQ(out.dropped(), 0u);
}

struct SweepSource final : ReceiverSource {
  ReceiverReading reading_at(std::int64_t t_ns) noexcept override {
    const double x = static_cast<double>(t_ns % 1'000'000'000) * 1e-9;
    return {-500.0 + 600.0 * x, 700.0 * x - 50.0, x > 0.3, x > 0.5, x > 0.9};  // saturates too
  }
};

TEST(NoAllocation, ReceiverThroughASession) {
  SweepSource source;
  ReceiverConfig rc;
  rc.heartbeat_ms = 100;
  ReceiverNode receiver(rc, source);
  static ArrayFrameSink<64> out;

  const long before = zenith::testing::allocation_count();
  std::size_t frames = 0;
  receiver.power_on(0, out);
  const auto sdo = [&](std::initializer_list<std::uint8_t> bytes, std::int64_t t) {
    deliver(receiver, make_frame(0x600u + receiver.node_id(), bytes), t, out);
  };
  sdo({0x40, 0x00, 0x21, 0, 0, 0, 0, 0}, 1 * kMs);   // read the level
  sdo({0x2B, 0x10, 0x21, 0, 0, 0, 0, 0}, 1 * kMs);   // averaging time 0: too low
  sdo({0x2B, 0x10, 0x21, 0, 20, 0, 0, 0}, 1 * kMs);  // averaging time 20 ms
  sdo({0x2F, 0x00, 0x18, 2, 2, 0, 0, 0}, 1 * kMs);   // every 2nd SYNC
  deliver(receiver, can::encode(can::NmtFrame{can::NmtCommand::kStart, 0}), 2 * kMs, out);
  for (int cycle = 1; cycle <= 300; ++cycle) {
    const std::int64_t t = cycle * 10 * kMs;
    receiver.advance(t, out);
    deliver(receiver, can::encode(can::Sync{}), t, out);
    if (cycle == 100) receiver.set_pdo_silent(true);
    if (cycle == 120) receiver.set_pdo_silent(false);
    if (cycle == 150) receiver.raise_error(0xFF00, t, out);
    if (cycle == 160) receiver.clear_error(0xFF00, t, out);
    if (cycle == 250) {
      deliver(receiver, can::encode(can::NmtFrame{can::NmtCommand::kResetNode, 0}), t, out);
      deliver(receiver, can::encode(can::NmtFrame{can::NmtCommand::kStart, 0}), t, out);
    }
    frames += out.size();
    out.clear();
  }
  EXPECT_EQ(zenith::testing::allocation_count(), before);
  EXPECT_GT(frames, 180u);  // TPDOs and heartbeats: the session ran
  EXPECT_GT(receiver.saturated_readings(), 0u);
  EXPECT_EQ(out.dropped(), 0u);
}

}  // namespace
}  // namespace zenith::plant::canopen
