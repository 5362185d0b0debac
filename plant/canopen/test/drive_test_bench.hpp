// A DriveNode, its scripted master and the steps every drive test needs.
#pragma once

#include <gtest/gtest.h>

#include <optional>

#include "plant/canopen/drive_node.hpp"
#include "plant/canopen/test/scripted_master.hpp"

namespace zenith::plant::canopen::testing {

struct DriveBench {
  explicit DriveBench(const DriveConfig& config = {}) : drive(config), master(drive) {
    master.power_on(0);
  }

  /// NMT start and the usual enable sequence by RPDO at t_ns, t_ns + 1 ms, t_ns + 2 ms.
  void start_and_enable(std::int64_t t_ns, std::int32_t target_pu = 0) {
    master.start(t_ns);
    master.rpdo(kCwShutdown, target_pu, t_ns);
    master.rpdo(kCwSwitchOnCmd, target_pu, t_ns + 1 * kMs);
    master.rpdo(kCwEnableOperationCmd, target_pu, t_ns + 2 * kMs);
    ASSERT_EQ(drive.drive_state(), DriveState::kOperationEnabled);
  }

  void feedback(std::int32_t position_pu, std::int32_t following_error_pu = 0,
                bool standstill = false) {
    DriveFeedback f = drive.feedback();
    f.position_actual_pu = position_pu;
    f.following_error_pu = following_error_pu;
    f.standstill = standstill;
    drive.set_feedback(f);
  }

  /// The statusword in the TPDO1 of the last call, if one was sent.
  std::optional<std::uint16_t> tpdo_statusword() const {
    for (const EmittedFrame& e : master.with_id(0x180u + drive.node_id())) {
      can::DriveStatus s;
      if (can::decode(e.frame, s).ok()) return s.statusword;
    }
    return std::nullopt;
  }

  DriveNode drive;
  ScriptedMaster master;
};

}  // namespace zenith::plant::canopen::testing
