// `calibration: run` in a case: the calibration procedure on the case's own plant draw before
// the case (docs/calibration.md, "On the bench"). Its passes are cases of their own: conical
// scan on the tracked satellite's beacon over the workspace, in virtual time, with the
// controller under test; zenith-calibrate fits calibration.yaml from their telemetry. The
// result is cached by what made it: the passes (so the plant configuration and seed, and the
// controller's configuration) and the controller and fit tool binaries.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/cases/test_case.hpp"
#include "bench/run/case_run.hpp"

namespace zenith::bench {

/// One calibration pass: maximum elevation and heading of a 70 s pass culminating at 39 s.
struct CalibrationPass {
  double max_elevation_deg = 0.0;
  double heading_deg = 0.0;
};

/// The procedure's passes: through the zenith from four headings, and lower passes.
const std::vector<CalibrationPass>& calibration_passes() noexcept;

/// The case file of calibration pass `k` on the plant and controller configuration of `c`:
/// its plant section with the tracked satellite's beacon and the receiver, workspace mode, the
/// conical scan from 5 s.
std::string calibration_pass_yaml(const TestCase& c, std::size_t k);

/// What the calibration cache is keyed by: the passes' case files and the bytes of the
/// controller and the fit tool. Hex, 16 digits.
std::string calibration_key(const TestCase& c, const RunOptions& o);

/// The cache folder when RunOptions::calibration_cache is empty: $XDG_CACHE_HOME/zenith/
/// calibrations, else $HOME/.cache/zenith/calibrations.
std::filesystem::path default_calibration_cache();

struct PlantCalibration {
  std::filesystem::path file;  ///< calibration.yaml in the cache
  std::filesystem::path fit_report;
  bool from_cache = false;
  double made_wall_s = 0.0;  ///< 0 from the cache
  std::string key;
};

/// The calibration of the case's plant draw: from the cache, or made now (then cached). Cases
/// and draws calibrating the same draw at once wait for one another (a lock file per key).
/// Throws std::runtime_error with the failed step (a pass's error, the fit's last words).
PlantCalibration calibrate_plant(const TestCase& c, const RunOptions& o);

/// The case as it runs after its calibration: the controller's config names the file.
TestCase with_calibration(const TestCase& c, const std::filesystem::path& file);

}  // namespace zenith::bench
