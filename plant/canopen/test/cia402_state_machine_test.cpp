// Every transition of the CiA 402 device control state machine, on the machine alone.
#include "plant/canopen/cia402_state_machine.hpp"

#include <gtest/gtest.h>

namespace zenith::plant::canopen {
namespace {

using S = DriveState;

Cia402StateMachine in_state(S target, std::int16_t qs_option = 2) {
  Cia402StateMachine m;
  m.power_on();
  if (target == S::kSwitchOnDisabled) return m;
  m.apply_controlword(kCwShutdown, qs_option);
  if (target == S::kReadyToSwitchOn) return m;
  m.apply_controlword(kCwSwitchOnCmd, qs_option);
  if (target == S::kSwitchedOn) return m;
  m.apply_controlword(kCwEnableOperationCmd, qs_option);
  if (target == S::kOperationEnabled) return m;
  if (target == S::kQuickStopActive) {
    m.apply_controlword(kCwQuickStopCmd, qs_option);
    return m;
  }
  m.fault(2);
  if (target == S::kFaultReactionActive) return m;
  m.standstill(qs_option);
  return m;
}

TEST(Cia402Controlword, DecodesTheCommandsOfTheStandard) {
  EXPECT_EQ(decode_controlword(0x0006), ControlCommand::kShutdown);
  EXPECT_EQ(decode_controlword(0x000E), ControlCommand::kShutdown);  // bit 3 is x
  EXPECT_EQ(decode_controlword(0x0007), ControlCommand::kSwitchOn);
  EXPECT_EQ(decode_controlword(0x000F), ControlCommand::kEnableOperation);
  EXPECT_EQ(decode_controlword(0x010F), ControlCommand::kEnableOperation);  // halt is not a cmd
  EXPECT_EQ(decode_controlword(0x0000), ControlCommand::kDisableVoltage);
  EXPECT_EQ(decode_controlword(0x000D), ControlCommand::kDisableVoltage);  // bit 1 low wins
  EXPECT_EQ(decode_controlword(0x0002), ControlCommand::kQuickStop);
  EXPECT_EQ(decode_controlword(0x000B), ControlCommand::kQuickStop);
  EXPECT_EQ(decode_controlword(0x0080), ControlCommand::kNone);
  EXPECT_EQ(decode_controlword(0x008F), ControlCommand::kNone);
}

TEST(Cia402Statusword, StateBitsReadBackAsTheirState) {
  EXPECT_EQ(state_bits(S::kNotReadyToSwitchOn), 0x0000);
  EXPECT_EQ(state_bits(S::kSwitchOnDisabled), 0x0040);
  EXPECT_EQ(state_bits(S::kReadyToSwitchOn), 0x0021);
  EXPECT_EQ(state_bits(S::kSwitchedOn), 0x0023);
  EXPECT_EQ(state_bits(S::kOperationEnabled), 0x0027);
  EXPECT_EQ(state_bits(S::kQuickStopActive), 0x0007);
  EXPECT_EQ(state_bits(S::kFaultReactionActive), 0x000F);
  EXPECT_EQ(state_bits(S::kFault), 0x0008);
  for (S s : {S::kNotReadyToSwitchOn, S::kSwitchOnDisabled, S::kReadyToSwitchOn, S::kSwitchedOn,
              S::kOperationEnabled, S::kQuickStopActive, S::kFaultReactionActive, S::kFault}) {
    EXPECT_EQ(state_of_statusword(state_bits(s) | kSwRemote | kSwVoltageEnabled), s)
        << to_string(s);
  }
}

TEST(Cia402StateMachine, PowerOnEndsInSwitchOnDisabled) {
  Cia402StateMachine m;
  EXPECT_EQ(m.state(), S::kNotReadyToSwitchOn);
  m.power_on();
  EXPECT_EQ(m.state(), S::kSwitchOnDisabled);
  m.power_off();
  EXPECT_EQ(m.state(), S::kNotReadyToSwitchOn);
}

struct Transition {
  S from;
  std::uint16_t controlword;
  S to;
  const char* name;
};

TEST(Cia402StateMachine, EveryCommandedTransition) {
  const Transition table[] = {
      {S::kSwitchOnDisabled, kCwShutdown, S::kReadyToSwitchOn, "2"},
      {S::kSwitchOnDisabled, kCwSwitchOnCmd, S::kSwitchOnDisabled, "switch on needs shutdown"},
      {S::kSwitchOnDisabled, kCwEnableOperationCmd, S::kSwitchOnDisabled, "no skip from SOD"},
      {S::kReadyToSwitchOn, kCwSwitchOnCmd, S::kSwitchedOn, "3"},
      {S::kReadyToSwitchOn, kCwEnableOperationCmd, S::kOperationEnabled, "3+4"},
      {S::kReadyToSwitchOn, kCwDisableVoltage, S::kSwitchOnDisabled, "7 disable voltage"},
      {S::kReadyToSwitchOn, kCwQuickStopCmd, S::kSwitchOnDisabled, "7 quick stop"},
      {S::kSwitchedOn, kCwEnableOperationCmd, S::kOperationEnabled, "4"},
      {S::kSwitchedOn, kCwShutdown, S::kReadyToSwitchOn, "6"},
      {S::kSwitchedOn, kCwDisableVoltage, S::kSwitchOnDisabled, "10 disable voltage"},
      {S::kSwitchedOn, kCwQuickStopCmd, S::kSwitchOnDisabled, "10 quick stop"},
      {S::kOperationEnabled, kCwSwitchOnCmd, S::kSwitchedOn, "5 disable operation"},
      {S::kOperationEnabled, kCwShutdown, S::kReadyToSwitchOn, "8"},
      {S::kOperationEnabled, kCwDisableVoltage, S::kSwitchOnDisabled, "9"},
      {S::kOperationEnabled, kCwQuickStopCmd, S::kQuickStopActive, "11"},
      {S::kOperationEnabled, 0x010F, S::kOperationEnabled, "halt stays enabled"},
      {S::kQuickStopActive, kCwDisableVoltage, S::kSwitchOnDisabled, "12 disable voltage"},
      {S::kQuickStopActive, kCwEnableOperationCmd, S::kQuickStopActive, "16 needs option 5..8"},
      {S::kQuickStopActive, kCwShutdown, S::kQuickStopActive, "shutdown ignored"},
      {S::kFault, kCwEnableOperationCmd, S::kFault, "fault ignores commands"},
      {S::kFault, kCwFaultResetCmd, S::kSwitchOnDisabled, "15"},
      {S::kFaultReactionActive, kCwFaultResetCmd, S::kFaultReactionActive, "reset waits"},
      {S::kOperationEnabled, 0x008F, S::kOperationEnabled, "bit 7 masks commands"},
  };
  for (const Transition& t : table) {
    Cia402StateMachine m = in_state(t.from);
    ASSERT_EQ(m.state(), t.from) << t.name;
    m.apply_controlword(t.controlword, 2);
    EXPECT_EQ(m.state(), t.to) << t.name << ": " << to_string(m.state());
  }
}

TEST(Cia402StateMachine, FaultResetNeedsARisingEdge) {
  Cia402StateMachine m = in_state(S::kSwitchOnDisabled);
  m.apply_controlword(kCwFaultResetCmd, 2);  // bit 7 already high when the fault comes
  m.fault(0);
  ASSERT_EQ(m.state(), S::kFault);
  EXPECT_FALSE(m.apply_controlword(kCwFaultResetCmd, 2));
  EXPECT_EQ(m.state(), S::kFault);
  m.apply_controlword(0x0000, 2);
  EXPECT_TRUE(m.apply_controlword(kCwFaultResetCmd, 2));
  EXPECT_EQ(m.state(), S::kSwitchOnDisabled);
}

TEST(Cia402StateMachine, QuickStopOptionsDecideWhereItEnds) {
  // 2: decelerate, then switch on disabled.
  Cia402StateMachine a = in_state(S::kQuickStopActive, 2);
  a.standstill(2);
  EXPECT_EQ(a.state(), S::kSwitchOnDisabled);
  // 6: decelerate, stay in quick stop active; enable operation returns (16).
  Cia402StateMachine b = in_state(S::kQuickStopActive, 6);
  b.standstill(6);
  EXPECT_EQ(b.state(), S::kQuickStopActive);
  b.apply_controlword(kCwEnableOperationCmd, 6);
  EXPECT_EQ(b.state(), S::kOperationEnabled);
  // 0: no deceleration phase.
  Cia402StateMachine c = in_state(S::kOperationEnabled, 0);
  c.apply_controlword(kCwQuickStopCmd, 0);
  EXPECT_EQ(c.state(), S::kSwitchOnDisabled);
  // The drive's own quick stop (RPDO timeout) from operation enabled.
  Cia402StateMachine d = in_state(S::kOperationEnabled);
  d.quick_stop(2);
  EXPECT_EQ(d.state(), S::kQuickStopActive);
}

TEST(Cia402StateMachine, FaultReactionDependsOnThePowerStage) {
  Cia402StateMachine enabled = in_state(S::kOperationEnabled);
  enabled.fault(2);
  EXPECT_EQ(enabled.state(), S::kFaultReactionActive);  // 13
  EXPECT_TRUE(enabled.power_stage_on());
  enabled.standstill(2);
  EXPECT_EQ(enabled.state(), S::kFault);  // 14
  EXPECT_FALSE(enabled.power_stage_on());

  Cia402StateMachine coast = in_state(S::kOperationEnabled);
  coast.fault(0);
  EXPECT_EQ(coast.state(), S::kFault);

  Cia402StateMachine off = in_state(S::kSwitchedOn);
  off.fault(2);
  EXPECT_EQ(off.state(), S::kFault);  // nothing to decelerate
}

}  // namespace
}  // namespace zenith::plant::canopen
