// decode_command: the command thread's check of a DDS command against the loop's last state.
#include "controller/acu/command_decode.hpp"

#include <gtest/gtest.h>

#include "controller/control/control_config.hpp"
#include "controller/supervision/supervisor.hpp"

namespace zenith::ctl {
namespace {

zenith_acu_AcuCommand point_to(double az_deg, double el_deg) {
  zenith_acu_AcuCommand s{};
  s.seq = 1;
  s.kind = zenith_acu_kCommandPointTo;
  s.az_deg = az_deg;
  s.el_deg = el_deg;
  s.mode = 1;
  return s;
}

TEST(CommandDecode, PointToIsAcceptedWhileHolding) {
  const ControlConfig control;
  CommandContext ctx;
  ctx.control = &control;
  ctx.phase = AcuPhase::kHolding;
  const DecodedCommand d = decode_command(point_to(0, 60), ctx);
  EXPECT_TRUE(d.ok) << d.reason;
  EXPECT_EQ(d.command.action, LoopAction::kLaw);
}

TEST(CommandDecode, ARejectionInFaultNamesTheLatchedFaults) {
  const ControlConfig control;
  CommandContext ctx;
  ctx.control = &control;
  ctx.phase = AcuPhase::kFault;
  ctx.faults = fault_bit(FaultCode::kEncoderFramesMissing) | kFaultDriveNotEnabled;
  const DecodedCommand d = decode_command(point_to(0, 60), ctx);
  EXPECT_FALSE(d.ok);
  EXPECT_EQ(d.reason,
            "state: point-to is not accepted in state fault "
            "(latched: encoder_frames_missing,drive_not_enabled)");
}

TEST(CommandDecode, ARejectionOutsideFaultSaysOnlyWhy) {
  const ControlConfig control;
  CommandContext ctx;
  ctx.control = &control;
  ctx.phase = AcuPhase::kInit;
  ctx.faults = kFaultStartupFailed;
  const DecodedCommand d = decode_command(point_to(0, 60), ctx);
  EXPECT_FALSE(d.ok);
  EXPECT_EQ(d.reason, "state: point-to is not accepted in state initialising");
}

TEST(CommandDecode, TrackingModeOnlyWithTheReceiver) {
  const ControlConfig control;
  CommandContext ctx;
  ctx.control = &control;
  ctx.phase = AcuPhase::kHolding;
  zenith_acu_AcuCommand s{};
  s.seq = 3;
  s.kind = zenith_acu_kCommandTrackingMode;
  s.mode = zenith_acu_kTrackingConical;
  DecodedCommand d = decode_command(s, ctx);
  EXPECT_FALSE(d.ok);
  EXPECT_EQ(d.reason,
            "kind: a tracking mode needs the tracking receiver (canopen.receiver.expected)");
  ctx.receiver_expected = true;
  d = decode_command(s, ctx);
  ASSERT_TRUE(d.ok) << d.reason;
  EXPECT_EQ(d.command.action, LoopAction::kTrackingMode);
  EXPECT_EQ(d.command.tracking_mode, tracking::TrackingMode::kConicalScan);
  s.mode = 4;
  d = decode_command(s, ctx);
  EXPECT_FALSE(d.ok);
  EXPECT_EQ(d.reason.rfind("mode: 4 is not a tracking mode", 0), 0u) << d.reason;
  EXPECT_STREQ(command_kind_name(zenith_acu_kCommandTrackingMode), "tracking_mode");
}

}  // namespace
}  // namespace zenith::ctl
