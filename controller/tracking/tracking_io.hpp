// What the tracker receives and returns each cycle: the seam with the ACU loop.
#pragma once

#include <cstdint>

#include "controller/kinematics/boresight.hpp"
#include "controller/tracking/tracking_config.hpp"

namespace zenith::ctl::tracking {

/// The tracking receiver's newest measurement (its TPDO).
struct ReceiverMeasurement {
  /// Receive time of the TPDO (bus clock); a new measurement whenever it changes. Its level
  /// belongs to the boresight at received_ns − receiver_latency_ns.
  std::int64_t received_ns = 0;
  double level_dbm = 0.0;
  double cn0_dbhz = 0.0;
  bool locked = false;
  bool level_valid = false;
};

struct TrackerInputs {
  std::int64_t sync_ns = 0;        ///< this cycle's SYNC
  ReceiverMeasurement receiver{};  ///< newest received (may be the last cycle's)
  Vec3 reference = Vec3::UnitZ();  ///< r(t_sync), the trajectory's direction, mount frame
  Vec3 boresight = Vec3::UnitZ();  ///< b̂, the β estimate at the SYNC, mount frame
  bool boresight_valid = false;
};

enum class TrackingState : std::uint8_t {
  kProgram,    ///< program track alone
  kAcquiring,  ///< scanning or climbing, no estimate yet
  kTracking,   ///< estimates coming in, correction applied
  kHolding,    ///< no signal: the last correction held (scans) or the memory track (step)
  kDecaying,   ///< no signal past the memory time: back to program track (scans), held (step)
  kSearching,  ///< step track's spiral search around the program direction
};
std::string_view to_string(TrackingState state) noexcept;

struct TrackerOutputs {
  /// o, tangent plane at r (rad): the law points at r' = Exp_r(o) = offset_boresight(r, o).
  Vec2 offset_rad = Vec2::Zero();
  Vec2 correction_rad = Vec2::Zero();  ///< o without the scan's own motion
  /// Estimated pointing offset: beacon − scan centre (scans), beacon − r (step), rad.
  Vec2 estimated_offset_rad = Vec2::Zero();
  TrackingMode mode = TrackingMode::kProgram;
  TrackingState state = TrackingState::kProgram;
  double level_dbm = 0.0;  ///< the receiver's, as received
  bool locked = false;
  double scan_phase_rad = 0.0;  ///< conical: angle on the circle; cross: sweep phase; else 0
  std::uint32_t estimates = 0;  ///< estimates (periods, sweeps, dwells) taken since the reset
};

/// One cycle as the mode algorithms see it.
struct CycleSample {
  std::int64_t now_ns = 0;
  double dt_s = 0.0;
  bool fresh = false;   ///< a new measurement arrived this cycle
  bool usable = false;  ///< fresh, locked, valid, and the boresight known at its time
  bool signal = false;  ///< locked and level valid (fresh or not)
  double level_dbm = 0.0;
  std::int64_t measured_ns = 0;      ///< the level's time: received − receiver latency
  Vec2 position_rad = Vec2::Zero();  ///< Log_r(b̂) at the level's time
};

}  // namespace zenith::ctl::tracking
