// The beacon metrics (docs/requirements.md, "Tracking"), from the plant's RF truth alone: the
// scan centre (bench/oracle/scan_centre.hpp) against the true beacon direction, the pattern's
// loss at the true off-axis angle, the times to acquire and to recover, and the controller's
// estimate of its offset against the true one. NaN in a case without the tracking receiver.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "bench/run/case_metrics.hpp"

namespace zenith::bench {

/// The scan centre is "acquired" once the RMS of its error over the next kAcquiredWindowNs is
/// within TRK-1's figure, kAcquiredDeg.
inline constexpr std::int64_t kAcquiredWindowNs = 10'000'000'000;
inline constexpr double kAcquiredDeg = 0.02;
/// A scan centre whose period holds a gap in the truth longer than this is not judged.
inline constexpr std::int64_t kMaxCentreGapNs = 50'000'000;

/// Adds beacon_centre_error_rms_deg, beacon_centre_error_max_deg, beacon_loss_mean_db,
/// beacon_loss_p99_db (over [from_ns, to_ns)), acquisition_s (from tracking.acquire_from_ns) and
/// recovery_s (from tracking.signal_back_ns), and offset_estimate_error_rms_deg to `m`; leaves
/// them as they are when the truth carries no receiver.
void beacon_metrics(const Collected& data, const TrackingFacts& tracking, std::int64_t from_ns,
                    std::int64_t to_ns, std::map<std::string, double>& m);

}  // namespace zenith::bench
