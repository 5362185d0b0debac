// A receiver on a still geostationary beacon, stepped at 1 ms with the boresight a given angle
// off the beacon: what the receiver tests share.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

#include "plant/rf/receiver_model.hpp"

namespace zenith::plant::rf::testing {

inline constexpr std::int64_t kStepNs = 1'000'000;

/// No inclination, no scintillation, lock at once: only what a test sets moves.
inline RfConfig still_config() {
  RfConfig c;
  c.beacon.geostationary.inclination_deg = 0.0;
  c.receiver.scintillation_sigma_db = 0.0;
  c.receiver.reacquisition_ms = 0;
  return c;
}

struct ReceiverRig {
  explicit ReceiverRig(const RfConfig& config, std::uint64_t seed = 7)
      : model(config, seed, kStepNs), beacon(model.beacon().direction_site(0)) {}

  /// The boresight off_axis_rad from the beacon (turned about a horizontal axis across it).
  Eigen::Vector3d boresight(double off_axis_rad) const {
    const Eigen::Vector3d axis = beacon.cross(Eigen::Vector3d::UnitZ()).normalized();
    return Eigen::AngleAxisd(off_axis_rad, axis) * beacon;
  }
  /// Steps from the last update (or 0) to t_ns inclusive, off_axis_rad from the beacon.
  void run_to(std::int64_t t_ns, double off_axis_rad = 0.0) {
    const Eigen::Vector3d b = boresight(off_axis_rad);
    for (; t_next_ns <= t_ns; t_next_ns += kStepNs) model.update(t_next_ns, b);
  }

  ReceiverModel model;
  Eigen::Vector3d beacon;
  std::int64_t t_next_ns = 0;
};

}  // namespace zenith::plant::rf::testing
