#include "controller/acu/acu_phase.hpp"

#include <algorithm>
#include <cstdio>

#include "controller/supervision/supervisor.hpp"

namespace zenith::ctl {

std::string_view to_string(AcuPhase phase) noexcept {
  switch (phase) {
    case AcuPhase::kInit:
      return "init";
    case AcuPhase::kStandby:
      return "standby";
    case AcuPhase::kTracking:
      return "tracking";
    case AcuPhase::kHolding:
      return "holding";
    case AcuPhase::kFault:
      return "fault";
    case AcuPhase::kStopped:
      return "stopped";
  }
  return "?";
}

AcuState validation_state(AcuPhase phase) noexcept {
  switch (phase) {
    case AcuPhase::kInit:
      return AcuState::kInitialising;
    case AcuPhase::kStandby:
    case AcuPhase::kStopped:
      return AcuState::kDisabled;
    case AcuPhase::kTracking:
    case AcuPhase::kHolding:
      return AcuState::kOperational;
    case AcuPhase::kFault:
      return AcuState::kFault;
  }
  return AcuState::kFault;
}

void fault_mask_text(std::uint32_t mask, char* out, std::size_t size) noexcept {
  if (size == 0) return;
  out[0] = '\0';
  std::size_t used = 0;
  const auto append = [&](std::string_view name) {
    const int n = std::snprintf(out + used, size - used, "%s%.*s", used == 0 ? "" : ",",
                                static_cast<int>(name.size()), name.data());
    if (n > 0) used = std::min(size - 1, used + static_cast<std::size_t>(n));
  };
  for (int code = 0; code < kFaultCount; ++code) {
    if (mask & fault_bit(static_cast<FaultCode>(code))) {
      append(to_string(static_cast<FaultCode>(code)));
    }
  }
  if (mask & kFaultStartupFailed) append("startup_failed");
  if (mask & kFaultDriveNotEnabled) append("drive_not_enabled");
  if (mask & kFaultForeignRpdo) append("foreign_rpdo");
}

}  // namespace zenith::ctl
