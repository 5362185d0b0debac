// The beacon the receiver listens to: a geostationary satellite or a tracked one along a table,
// as the `beacon:` section chooses.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <variant>

#include "plant/rf/geo_beacon.hpp"
#include "plant/rf/track_beacon.hpp"

namespace zenith::plant::rf {

class Beacon {
 public:
  /// Throws std::invalid_argument for a track kind with a bad table.
  explicit Beacon(const BeaconParams& params);

  /// The unit direction to the beacon in the site frame (ENU) at t_ns. Never allocates.
  Eigen::Vector3d direction_site(std::int64_t t_ns) const noexcept;
  /// One line for the plant's summary: the kind and where a case writer finds the beacon.
  std::string summary() const;

 private:
  std::variant<GeoBeacon, TrackBeacon> source_;
};

}  // namespace zenith::plant::rf
