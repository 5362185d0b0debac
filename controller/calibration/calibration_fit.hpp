// The calibration's fit: the pointing model's parameters from sightings, by Levenberg–Marquardt
// (docs/calibration.md). A sighting pairs the upper encoders' readings with where the RF
// boresight truly pointed (a beacon's direction, corrected by the scan's measured offset). The
// residual of a sighting is the model's boresight against the target, as a tangent-plane error at
// the target (2 rows, rad); the parameters are fitted in units of their typical size.
//
// Identifiability: the singular values of the scaled Jacobian tell which combinations of
// parameters the sightings can separate. A combination whose singular value is below
// `rank_threshold` × the largest moves the boresight by less than that share of what the best
// determined one does: the data cannot tell it from noise. Over the whole catalogue such
// combinations always exist (a shift of all hinges along z moves no boresight, for one); the fit
// refuses a fitted set that contains one, naming it, rather than returning values the sightings
// did not determine.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "controller/calibration/pointing_model.hpp"

namespace zenith::ctl::calibration {

struct Sighting {
  JointAngles beta_measured_rad{};
  Vec3 target_site = Vec3::UnitZ();  ///< where the RF boresight truly pointed, site ENU, unit
};

/// A combination of parameters the data do not determine: the right singular vector of a
/// singular value below the threshold, its largest components first.
struct Combination {
  double singular_value = 0.0;                  ///< relative to the largest
  std::vector<std::pair<int, double>> weights;  ///< (parameter index, weight), |weight| ≥ 0.1
};

struct Identifiability {
  std::vector<double> singular_values;  ///< relative to the largest, descending
  std::vector<Combination> unidentified;
};

struct FitSettings {
  std::vector<int> fitted;  ///< parameter indices (pointing_model.hpp's catalogue)
  int max_iterations = 50;
  double rank_threshold = 1e-4;
  /// false: a fitted set with an unidentified combination is refused. true: only the identified
  /// combinations are fitted (a truncated SVD), the others stay where they start and are
  /// reported in FitResult::fitted_set.
  bool identified_part_only = false;
  /// Stop when an iteration lowers the sum of squares by less than this share.
  double relative_tolerance = 1e-12;
  /// A prior on every fitted parameter, centred on the start, of this many typical sizes (0: no
  /// prior), weighed against sightings of `sighting_sigma_rad` each: what the sightings barely
  /// determine then stays near the nominal instead of soaking up their noise.
  double prior_sigma_scales = 0.0;
  double sighting_sigma_rad = 5e-4;
};

struct FitResult {
  PointingModel model;
  std::vector<int> fitted;
  std::vector<double> values;           ///< each fitted parameter's change from the start
  std::vector<double> standard_errors;  ///< each fitted parameter's, its unit
  double rms_before_rad = 0.0;
  double rms_after_rad = 0.0;
  int iterations = 0;
  Identifiability catalogue;  ///< over every parameter, at the solution
  Identifiability fitted_set;
};

/// Every parameter of the catalogue, in order.
std::vector<int> all_parameters();

/// The documented reduced set (docs/calibration.md): the upper encoders' zero offsets, the
/// reflector's offset and the site alignment: what a typical mount is off by most, and what
/// sightings over the workspace separate well.
std::vector<int> default_fitted_set();

/// Identifiability of `indices` at `model` for the sightings (singular values of the scaled
/// Jacobian). Throws std::invalid_argument when a sighting's readings close no pose.
Identifiability identifiability(const PointingModel& model, const MountGeometry& nominal,
                                std::span<const Sighting> sightings, std::span<const int> indices,
                                double rank_threshold);

/// Fits `settings.fitted` from `start`. Throws std::invalid_argument, with the reason, for an
/// empty or unknown fitted set, too few sightings (fewer rows than parameters), readings that
/// close no pose, or a fitted set the sightings leave unidentified (the combinations named).
FitResult fit(const PointingModel& start, const MountGeometry& nominal,
              std::span<const Sighting> sightings, const FitSettings& settings);

/// "0.71 legs[0].upper_hinge_m.z − 0.70 legs[1].upper_hinge_m.z": a combination for a report.
std::string describe(const Combination& combination);

}  // namespace zenith::ctl::calibration
