// Commands the control law accepts (the ACU maps the DDS command topic onto these), and the ACU
// states they are checked against. Site-frame directions: site_frame.hpp.
#pragma once

#include <cstdint>
#include <string_view>
#include <variant>
#include <vector>

#include "controller/control/control_config.hpp"
#include "controller/control/site_frame.hpp"

namespace zenith::ctl {

/// The ACU's state as the ACU loop's state machine sees it; only used to accept or refuse commands.
enum class AcuState {
  kInitialising,  ///< nodes booting / being configured
  kDisabled,      ///< drives not in Operation Enabled
  kOperational,   ///< drives enabled and following targets
  kFault,         ///< a fault is latched
};

std::string_view to_string(AcuState state) noexcept;
std::string_view to_string(ControlMode mode) noexcept;

/// Stay where the antenna is commanded now.
struct HoldCommand {};

/// Slew along the great circle to a site direction, then hold.
struct PointToCommand {
  SitePointing target;
};

/// Slew to the configured stow pointing, then hold.
struct StowCommand {};

struct TrackPoint {
  std::int64_t t_ns = 0;  ///< bus time
  SitePointing site;
};

/// A time-tagged table of site directions, followed by interpolation (program_track.hpp).
struct ProgramTrackCommand {
  std::vector<TrackPoint> points;
};

/// Joint or workspace closed loop; the switch is bumpless.
struct ModeCommand {
  ControlMode mode = ControlMode::kWorkspace;
};

using Command =
    std::variant<HoldCommand, PointToCommand, StowCommand, ProgramTrackCommand, ModeCommand>;

std::string_view command_name(const Command& command) noexcept;

}  // namespace zenith::ctl
