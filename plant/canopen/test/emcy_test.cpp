// EMCY producer: one EMCY per new error, error register 0x1001 consistent with the active
// errors, the error reset EMCY when the last error clears.
#include <gtest/gtest.h>

#include "plant/canopen/error_state.hpp"
#include "plant/canopen/test/scripted_master.hpp"

namespace zenith::plant::canopen {
namespace {

using testing::is_upload;
using testing::kMs;
using testing::ScriptedMaster;

TEST(ErrorRegister, BitsFollowTheErrorClass) {
  EXPECT_EQ(error_register_bits(0x0000), 0x00);
  EXPECT_EQ(error_register_bits(0x1000), 0x01);
  EXPECT_EQ(error_register_bits(0x2310), 0x03);
  EXPECT_EQ(error_register_bits(0x3210), 0x05);
  EXPECT_EQ(error_register_bits(0x4310), 0x09);
  EXPECT_EQ(error_register_bits(0x8130), 0x11);
  EXPECT_EQ(error_register_bits(0x8250), 0x11);
  EXPECT_EQ(error_register_bits(0x8611), 0x01);
  EXPECT_EQ(error_register_bits(0x7121), 0x01);
  EXPECT_EQ(error_register_bits(0xFF01), 0x81);
}

TEST(Emcy, EachNewErrorOnceAndTheResetWhenTheLastClears) {
  SlaveNode node(SlaveConfig{0x12, 0, {}, 0, 0.0});
  ScriptedMaster master(node);
  master.power_on(0);
  master.out.clear();
  node.raise_error(0x2310, 1 * kMs, master.out, {0xA, 0xB, 0xC, 0xD, 0xE});
  ASSERT_EQ(master.out.size(), 1u);
  EXPECT_EQ(master.out[0].frame.id, 0x092u);
  EXPECT_EQ(master.out[0].frame.len, 8);
  EXPECT_EQ(master.out[0].due_ns, 1 * kMs);
  auto emcys = master.emcys();
  EXPECT_EQ(emcys[0].error_code, 0x2310);
  EXPECT_EQ(emcys[0].error_register, 0x03);
  EXPECT_EQ(emcys[0].manufacturer_data, (std::array<std::uint8_t, 5>{0xA, 0xB, 0xC, 0xD, 0xE}));
  EXPECT_TRUE(is_upload(master.read(0x1001, 0, 2 * kMs), 0x03, 1));

  master.out.clear();
  node.raise_error(0x2310, 3 * kMs, master.out);
  EXPECT_TRUE(master.out.empty());  // already active
  node.raise_error(0x4210, 4 * kMs, master.out);
  ASSERT_EQ(master.emcys().size(), 1u);
  EXPECT_EQ(master.emcys()[0].error_register, 0x0B);

  master.out.clear();
  node.clear_error(0x2310, 5 * kMs, master.out);
  EXPECT_TRUE(master.out.empty());  // another error is still active
  EXPECT_EQ(node.error_register(), 0x09);
  node.clear_error(0x1234, 6 * kMs, master.out);
  EXPECT_TRUE(master.out.empty());
  node.clear_error(0x4210, 7 * kMs, master.out);
  ASSERT_EQ(master.emcys().size(), 1u);
  EXPECT_EQ(master.emcys()[0].error_code, 0x0000);
  EXPECT_EQ(master.emcys()[0].error_register, 0x00);
  EXPECT_EQ(master.emcys()[0].manufacturer_data, (std::array<std::uint8_t, 5>{}));
  EXPECT_TRUE(is_upload(master.read(0x1001, 0, 8 * kMs), 0x00, 1));
}

TEST(Emcy, ResetNodeForgetsErrorsResetCommunicationKeepsThem) {
  SlaveNode node(SlaveConfig{0x12, 0, {}, 0, 0.0});
  ScriptedMaster master(node);
  master.power_on(0);
  node.raise_error(0x5000, 1 * kMs, master.out);
  master.nmt(can::NmtCommand::kResetCommunication, 2 * kMs);
  EXPECT_TRUE(is_upload(master.read(0x1001, 0, 3 * kMs), 0x01, 1));
  master.nmt(can::NmtCommand::kResetNode, 4 * kMs);
  EXPECT_TRUE(is_upload(master.read(0x1001, 0, 5 * kMs), 0x00, 1));
  EXPECT_EQ(node.errors().active_count(), 0u);
}

TEST(Emcy, NothingWhilePoweredOff) {
  SlaveNode node(SlaveConfig{0x12, 0, {}, 0, 0.0});
  testing::Sink out;
  node.raise_error(0x5000, 1 * kMs, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.error_register(), 0);
}

}  // namespace
}  // namespace zenith::plant::canopen
