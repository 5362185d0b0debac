// Sightings from a tracking run's telemetry (the bench's telemetry.csv): each conical-scan period
// the controller accepted is one sighting. The beacon is the tracked satellite itself, so its
// direction is the commanded one (commanded_az_deg, commanded_el_deg: the ephemeris on the site);
// the tracker's estimate (tracking_offset_xel_deg, _el_deg) is where the beacon is from the scan's
// centre; so the centre, where the RF boresight truly pointed on average, is the beacon moved back
// by that estimate. Its readings are the encoders' (beta1_rad..beta3_rad) averaged over the period.
//
// A period counts when the controller tracked throughout (state tracking, tracking state
// tracking, a valid estimate every cycle), after the first `skip_estimates` estimates (the
// correction converging), and below `max_elevation_deg`.
#pragma once

#include <vector>

#include "controller/calibration/calibration_fit.hpp"
#include "tools/calibrate/csv_table.hpp"

namespace zenith::calibrate {

struct SightingOptions {
  int skip_estimates = 10;
  double max_elevation_deg = 80.0;  ///< above, the period's sky axes turn too fast
};

struct SightingStats {
  int periods = 0;   ///< scan periods seen
  int accepted = 0;  ///< sightings kept
};

/// The sightings of one telemetry table; throws CsvError when a column is missing.
std::vector<ctl::calibration::Sighting> sightings_from_telemetry(const CsvTable& telemetry,
                                                                 const SightingOptions& options,
                                                                 SightingStats& stats);

}  // namespace zenith::calibrate
