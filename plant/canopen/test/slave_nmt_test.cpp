// CiA 301 NMT: boot-up, every command and state, addressing, what each reset restores.
#include <gtest/gtest.h>

#include "plant/canopen/encoder_node.hpp"
#include "plant/canopen/test/scripted_master.hpp"

namespace zenith::plant::canopen {
namespace {

using can::NmtCommand;
using can::NmtState;
using testing::kMs;
using testing::ScriptedMaster;

struct FixedSource final : EncoderSource {
  std::uint32_t position_counts(std::int64_t) noexcept override { return 1234; }
};

std::uint8_t heartbeat_state(const EmittedFrame& e) { return e.frame.data[0]; }

TEST(SlaveNmt, NothingBeforePowerOn) {
  SlaveNode node(SlaveConfig{0x21, 0x12345678, {}, 100, 0.0});
  ScriptedMaster master(node);
  EXPECT_EQ(node.nmt_state(), NmtState::kBootUp);
  EXPECT_EQ(node.next_deadline_ns(), kNever);
  master.read(0x1000, 0, 1 * kMs);
  EXPECT_TRUE(master.out.empty());
  master.nmt(NmtCommand::kStart, 2 * kMs);
  EXPECT_EQ(node.nmt_state(), NmtState::kBootUp);
}

TEST(SlaveNmt, PowerOnSendsBootUpAndEntersPreOperational) {
  SlaveNode node(SlaveConfig{0x21, 0x12345678, {}, 0, 0.0});
  ScriptedMaster master(node);
  master.power_on(5 * kMs);
  ASSERT_EQ(master.out.size(), 1u);
  EXPECT_EQ(master.out[0].frame.id, 0x721u);
  EXPECT_EQ(master.out[0].frame.len, 1);
  EXPECT_EQ(heartbeat_state(master.out[0]), 0x00);
  EXPECT_EQ(master.out[0].due_ns, 5 * kMs);
  EXPECT_EQ(node.nmt_state(), NmtState::kPreOperational);
  EXPECT_EQ(node.next_deadline_ns(), kNever);  // heartbeat off
}

TEST(SlaveNmt, EveryCommandReachesItsState) {
  SlaveNode node(SlaveConfig{0x21, 0, {}, 0, 0.0});
  ScriptedMaster master(node);
  master.power_on(0);
  struct Step {
    NmtCommand command;
    NmtState expected;
  };
  const Step steps[] = {
      {NmtCommand::kStart, NmtState::kOperational},
      {NmtCommand::kEnterPreOperational, NmtState::kPreOperational},
      {NmtCommand::kStop, NmtState::kStopped},
      {NmtCommand::kStart, NmtState::kOperational},
      {NmtCommand::kStop, NmtState::kStopped},
      {NmtCommand::kEnterPreOperational, NmtState::kPreOperational},
      {NmtCommand::kStop, NmtState::kStopped},
      {NmtCommand::kResetCommunication, NmtState::kPreOperational},
      {NmtCommand::kStart, NmtState::kOperational},
      {NmtCommand::kResetNode, NmtState::kPreOperational},
  };
  std::int64_t t = 1 * kMs;
  for (const Step& s : steps) {
    master.nmt(s.command, t);
    EXPECT_EQ(node.nmt_state(), s.expected) << "command " << int(s.command);
    const bool is_reset =
        s.command == NmtCommand::kResetNode || s.command == NmtCommand::kResetCommunication;
    // A reset sends the boot-up message; a state change alone sends nothing.
    ASSERT_EQ(master.out.size(), is_reset ? 1u : 0u);
    if (is_reset) {
      EXPECT_EQ(heartbeat_state(master.out[0]), 0);
    }
    t += kMs;
  }
}

TEST(SlaveNmt, AddressedToThisNodeOrToAll) {
  SlaveNode node(SlaveConfig{0x21, 0, {}, 0, 0.0});
  ScriptedMaster master(node);
  master.power_on(0);
  master.nmt(NmtCommand::kStart, 0x22, 1 * kMs);
  EXPECT_EQ(node.nmt_state(), NmtState::kPreOperational);
  master.nmt(NmtCommand::kStart, 0, 2 * kMs);
  EXPECT_EQ(node.nmt_state(), NmtState::kOperational);
  master.nmt(NmtCommand::kStop, 0x21, 3 * kMs);
  EXPECT_EQ(node.nmt_state(), NmtState::kStopped);
  // Malformed NMT frames change nothing: wrong length, unknown command, remote request.
  master.send(testing::make_frame(0x000, {0x01, 0x21, 0x00}), 4 * kMs);
  master.send(testing::make_frame(0x000, {0x03, 0x21}), 5 * kMs);
  can::CanFrame rtr = testing::make_frame(0x000, {0x01, 0x21});
  rtr.flags = can::kFlagRtr;
  master.send(rtr, 6 * kMs);
  EXPECT_EQ(node.nmt_state(), NmtState::kStopped);
}

TEST(SlaveNmt, HeartbeatCarriesTheState) {
  SlaveNode node(SlaveConfig{0x21, 0, {}, 10, 0.0});
  ScriptedMaster master(node);
  master.power_on(0);
  master.advance(10 * kMs);
  ASSERT_EQ(master.out.size(), 1u);
  EXPECT_EQ(heartbeat_state(master.out[0]), 127);
  master.nmt(NmtCommand::kStart, 15 * kMs);
  master.advance(20 * kMs);
  ASSERT_EQ(master.out.size(), 1u);
  EXPECT_EQ(heartbeat_state(master.out[0]), 5);
  master.nmt(NmtCommand::kStop, 25 * kMs);
  master.advance(30 * kMs);
  ASSERT_EQ(master.out.size(), 1u);
  EXPECT_EQ(heartbeat_state(master.out[0]), 4);  // heartbeats go on in stopped
}

TEST(SlaveNmt, StoppedServesNoSdoAndSendsNoEmcy) {
  SlaveNode node(SlaveConfig{0x21, 0, {}, 0, 0.0});
  ScriptedMaster master(node);
  master.power_on(0);
  master.nmt(NmtCommand::kStop, 1 * kMs);
  master.read(0x1000, 0, 2 * kMs);
  EXPECT_TRUE(master.out.empty());
  master.out.clear();
  node.raise_error(0x5000, 3 * kMs, master.out);
  EXPECT_TRUE(master.out.empty());
  EXPECT_EQ(node.error_register(), 0x01);  // recorded all the same
  master.nmt(NmtCommand::kEnterPreOperational, 4 * kMs);
  EXPECT_TRUE(testing::is_upload(master.read(0x1001, 0, 5 * kMs), 0x01, 1));
}

TEST(SlaveNmt, ResetCommunicationKeepsApplicationObjectsResetNodeDoesNot) {
  FixedSource source;
  EncoderConfig config;
  config.heartbeat_ms = 100;
  EncoderNode node(config, source);
  ScriptedMaster master(node);
  master.power_on(0);
  ASSERT_TRUE(testing::is_download_ok(master.write(0x1017, 0, 50, 2, 1 * kMs)));
  ASSERT_TRUE(testing::is_download_ok(master.write(0x1800, 2, 3, 1, 2 * kMs)));
  ASSERT_TRUE(testing::is_download_ok(master.write(0x6200, 0, 20, 2, 3 * kMs)));
  ASSERT_TRUE(testing::is_download_ok(master.write(0x6001, 0, 4096, 4, 4 * kMs)));
  master.start(5 * kMs);

  master.nmt(NmtCommand::kResetCommunication, 6 * kMs);
  ASSERT_EQ(master.out.size(), 1u);
  EXPECT_EQ(master.out[0].frame.id, 0x711u);
  EXPECT_EQ(heartbeat_state(master.out[0]), 0);
  EXPECT_EQ(node.nmt_state(), NmtState::kPreOperational);
  EXPECT_TRUE(testing::is_upload(master.read(0x1017, 0, 7 * kMs), 100, 2));
  EXPECT_TRUE(testing::is_upload(master.read(0x1800, 2, 7 * kMs), 254, 1));
  EXPECT_TRUE(testing::is_upload(master.read(0x6200, 0, 7 * kMs), 20, 2));
  EXPECT_TRUE(testing::is_upload(master.read(0x6001, 0, 7 * kMs), 4096, 4));
  EXPECT_EQ(node.next_deadline_ns(), 6 * kMs + 100 * kMs);  // heartbeat restarted at the reset

  master.nmt(NmtCommand::kResetNode, 8 * kMs);
  ASSERT_EQ(master.out.size(), 1u);
  EXPECT_EQ(heartbeat_state(master.out[0]), 0);
  EXPECT_TRUE(testing::is_upload(master.read(0x6200, 0, 9 * kMs), 10, 2));
  EXPECT_TRUE(testing::is_upload(master.read(0x6001, 0, 9 * kMs), 65536, 4));
}

TEST(SlaveNmt, PowerOffSilencesTheNodeUntilPowerOn) {
  SlaveNode node(SlaveConfig{0x21, 0, {}, 10, 0.0});
  ScriptedMaster master(node);
  master.power_on(0);
  master.start(1 * kMs);
  node.power_off();
  EXPECT_EQ(node.nmt_state(), NmtState::kBootUp);
  EXPECT_EQ(node.next_deadline_ns(), kNever);
  master.advance(100 * kMs);
  EXPECT_TRUE(master.out.empty());
  master.read(0x1000, 0, 101 * kMs);
  EXPECT_TRUE(master.out.empty());
  master.power_on(200 * kMs);
  ASSERT_EQ(master.out.size(), 1u);
  EXPECT_EQ(node.nmt_state(), NmtState::kPreOperational);
  EXPECT_EQ(node.next_deadline_ns(), 210 * kMs);
}

}  // namespace
}  // namespace zenith::plant::canopen
