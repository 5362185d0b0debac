// What a DriveNode and the plant's drive physics exchange: plain data, no calls back.
//   the node  -> physics: DriveDemand  (DriveNode::demand())
//   physics -> the node:  DriveFeedback (DriveNode::set_feedback(), before each SYNC)
#pragma once

#include <cstdint>

namespace zenith::plant::canopen {

struct DriveDemand {
  /// Torque on: operation enabled, quick stop active, fault reaction active.
  bool power_stage_enabled = false;
  /// Decelerate to standstill (quick stop active or fault reaction active), then report
  /// DriveFeedback::standstill; with quick stop options 5..8 the drive then holds still.
  bool quick_stop_active = false;
  bool fault_reaction_active = false;  ///< the deceleration is a fault reaction
  bool halt = false;                   ///< controlword bit 8 in operation enabled: stop and hold
  std::int16_t quick_stop_option_code = 2;  ///< 0x605A, to pick the ramp
  /// The CSP command: the latest target latched at a SYNC (on enabling: the position actual).
  std::int32_t csp_target_pu = 0;
  std::int64_t target_latched_ns = 0;      ///< SYNC timestamp that latched csp_target_pu
  std::uint64_t latched_target_count = 0;  ///< targets latched since power on
};

struct DriveFeedback {
  std::int32_t position_actual_pu = 0;    ///< 0x6064
  std::int32_t velocity_actual_pu_s = 0;  ///< 0x606C
  std::int32_t following_error_pu = 0;    ///< 0x60F4, demand minus actual
  bool standstill = false;                ///< at rest: completes a quick stop or fault reaction
  bool internal_limit = false;            ///< statusword bit 11 (torque, speed or position limit)
};

}  // namespace zenith::plant::canopen
