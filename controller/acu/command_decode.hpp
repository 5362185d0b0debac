// From an AcuCommand sample (IDL) to what the loop applies: the raw fields are checked here
// (kind, mode, sizes), the physics of the command (NaN, workspace, rates, times, state) by the
// control law's validation in prepare(). Runs on the command thread; allocates.
#pragma once

#include <cstdint>
#include <string>

#include "acu.h"
#include "controller/acu/acu_phase.hpp"
#include "controller/acu/loop_command.hpp"

namespace zenith::ctl {

struct DecodedCommand {
  bool ok = false;
  std::string reason;  ///< when !ok: which field and why
  LoopCommand command;
};

/// What the command thread knows of the loop when it validates a command.
struct CommandContext {
  const ControlConfig* control = nullptr;
  AcuPhase phase = AcuPhase::kInit;
  std::int64_t now_ns = 0;                 ///< the loop's last SYNC
  Vec3 current_boresight = Vec3::UnitZ();  ///< commanded now, mount frame
  std::uint32_t faults = 0;                ///< latched (AcuStatus.faults), named when in fault
  bool receiver_expected = false;          ///< tracking modes are accepted
};

DecodedCommand decode_command(const zenith_acu_AcuCommand& sample, const CommandContext& context);

const char* command_kind_name(std::uint8_t kind) noexcept;

}  // namespace zenith::ctl
