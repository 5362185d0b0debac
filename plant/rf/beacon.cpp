#include "plant/rf/beacon.hpp"

#include <fmt/format.h>

namespace zenith::plant::rf {
namespace {

std::variant<GeoBeacon, TrackBeacon> make_source(const BeaconParams& p) {
  if (p.kind == BeaconKind::track) return TrackBeacon(p.track);
  return GeoBeacon(p.geostationary);
}

}  // namespace

Beacon::Beacon(const BeaconParams& params) : source_(make_source(params)) {}

Eigen::Vector3d Beacon::direction_site(std::int64_t t_ns) const noexcept {
  return std::visit([t_ns](const auto& s) { return s.direction_site(t_ns); }, source_);
}

std::string Beacon::summary() const {
  if (const auto* geo = std::get_if<GeoBeacon>(&source_)) return geo->summary();
  const auto& track = std::get<TrackBeacon>(source_);
  const SitePointing first = site_pointing(track.direction_site(0));
  return fmt::format("track from {:.3f} s to {:.3f} s, first at az {:.3f} el {:.3f} deg",
                     track.first_s(), track.last_s(), first.azimuth_deg, first.elevation_deg);
}

}  // namespace zenith::plant::rf
