// The upper-encoder samples the control law receives, and their age compensation.
//
// The encoders transmit every 10 ms on their own, slightly drifting clocks (DESIGN.md §4), so at
// a SYNC the newest β of each leg is between about 0.6 and 10.6 ms old, and differently old for
// each leg. Feeding those back as they are would put a varying delay into the loop and a
// tracking error of rate × age (0.01° at 1°/s and 10 ms). Each β is therefore carried forward
// to the SYNC with its joint's rate:
//   β_i(t_sync) = β_i + β̇_i · (t_sync − (t_receive,i − latency)),
// β̇_i taken from the drives' position actual (α̇ = β̇ in the mirror-symmetric mount; the
// motor-side encoder is far finer than β, so its difference quotient is a clean rate).
#pragma once

#include <array>
#include <cstdint>

#include "controller/kinematics/conventions.hpp"

namespace zenith::ctl {

struct BetaSample {
  double beta_rad = 0.0;        ///< decoded angle (counts + ½ LSB, see the ACU's decoder)
  std::int64_t receive_ns = 0;  ///< bus receive timestamp of the frame
  bool valid = false;           ///< decoded from a frame received since start, no error flag
};

using BetaSamples = std::array<BetaSample, 3>;

struct CompensatedBeta {
  JointAngles beta_rad{};
  std::int64_t oldest_age_ns = 0;  ///< of the three samples, at the SYNC
  bool valid = false;              ///< all three valid and no older than the limit
};

/// Carries each sample forward to `sync_ns`. Samples from the future (receive after the SYNC,
/// clock trouble) count as age 0.
CompensatedBeta compensate_beta_age(const BetaSamples& samples, const JointAngles& rate_rad_s,
                                    std::int64_t sync_ns, std::int64_t latency_ns,
                                    std::int64_t max_age_ns) noexcept;

}  // namespace zenith::ctl
