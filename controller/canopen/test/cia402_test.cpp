// The statusword decoding, against the CiA 402 table and against the plant's own encoding.
#include <gtest/gtest.h>

#include <type_traits>

#include "controller/canopen/cia402.hpp"
#include "plant/canopen/cia402_state_machine.hpp"

namespace zenith::ctl::canopen {
namespace {

TEST(Cia402, EveryStateFromItsStatusword) {
  struct Case {
    std::uint16_t statusword;
    DriveState state;
  };
  const Case cases[] = {
      {0x0000, DriveState::kNotReadyToSwitchOn},
      {0x0020, DriveState::kNotReadyToSwitchOn},
      {0x0240, DriveState::kSwitchOnDisabled},
      {0x0260, DriveState::kSwitchOnDisabled},
      {0x0231, DriveState::kReadyToSwitchOn},
      {0x0233, DriveState::kSwitchedOn},
      {0x1237, DriveState::kOperationEnabled},
      {0x0637, DriveState::kOperationEnabled},
      {0x0217, DriveState::kQuickStopActive},
      {0x021F, DriveState::kFaultReactionActive},
      {0x023F, DriveState::kFaultReactionActive},
      {0x0208, DriveState::kFault},
      {0x2228, DriveState::kFault},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(decode_drive_state(c.statusword), c.state) << std::hex << c.statusword;
  }
  // Bits other than 0..3, 5, 6 never change the state.
  for (const Case& c : cases) {
    EXPECT_EQ(decode_drive_state(static_cast<std::uint16_t>(c.statusword | 0xFF90)), c.state);
  }
}

TEST(Cia402, PatternsOutsideTheTableAreInvalid) {
  for (const int sw : {0x0001, 0x0003, 0x0041, 0x0002, 0x0004, 0x0009, 0x000B, 0x0048}) {
    EXPECT_EQ(decode_drive_state(static_cast<std::uint16_t>(sw)), DriveState::kInvalid)
        << std::hex << sw;
  }
  int valid = 0;
  for (unsigned bits = 0; bits < 0x80; ++bits) {
    if (decode_drive_state(static_cast<std::uint16_t>(bits & 0x6F)) != DriveState::kInvalid)
      ++valid;
  }
  EXPECT_GT(valid, 8);
}

TEST(Cia402, AgreesWithThePlantForEveryState) {
  // One enumeration on both sides (the DDS contract's); the statusword coding is written apart.
  static_assert(std::is_same_v<DriveState, plant::canopen::DriveState>);
  for (const DriveState state :
       {DriveState::kNotReadyToSwitchOn, DriveState::kSwitchOnDisabled,
        DriveState::kReadyToSwitchOn, DriveState::kSwitchedOn, DriveState::kOperationEnabled,
        DriveState::kQuickStopActive, DriveState::kFaultReactionActive, DriveState::kFault}) {
    EXPECT_EQ(decode_drive_state(plant::canopen::state_bits(state)), state) << to_string(state);
  }
  EXPECT_EQ(to_string(DriveState::kQuickStopActive), "quick_stop_active");
}

TEST(Cia402, ControlwordsAreTheProfileCommands) {
  using plant::canopen::ControlCommand;
  EXPECT_EQ(plant::canopen::decode_controlword(kCwShutdown), ControlCommand::kShutdown);
  EXPECT_EQ(plant::canopen::decode_controlword(kCwSwitchOn), ControlCommand::kSwitchOn);
  EXPECT_EQ(plant::canopen::decode_controlword(kCwEnableOperation),
            ControlCommand::kEnableOperation);
  EXPECT_EQ(plant::canopen::decode_controlword(kCwDisableVoltage), ControlCommand::kDisableVoltage);
  EXPECT_EQ(plant::canopen::decode_controlword(kCwQuickStop), ControlCommand::kQuickStop);
  EXPECT_EQ(kCwFaultReset & 0x80, 0x80);
}

}  // namespace
}  // namespace zenith::ctl::canopen
