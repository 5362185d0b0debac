#include "bench/cases/plant_beacon.hpp"

#include <variant>

namespace zenith::bench {

using config::Loc;
using config::YamlReader;

bool read_beacon_from(const YamlReader& r, const YAML::Node& plant, const Loc& plant_loc,
                      const TestCase& tc) {
  if (!plant.IsMap()) return false;
  const YAML::Node beacon = plant["beacon"];
  if (!beacon || !beacon.IsMap() || !beacon["from"]) return false;
  const Loc loc = plant_loc.child("beacon", YamlReader::line_of(beacon, plant_loc.line));
  const YAML::Node from = beacon["from"];
  const Loc from_loc = loc.child("from", YamlReader::line_of(from, loc.line));
  (void)r.choice(from, from_loc, {"trajectory"});
  const YAML::Node kind = beacon["kind"];
  if (!kind || !kind.IsScalar() || kind.Scalar() != "track") {
    r.fail(from_loc, "needs kind: track (the beacon follows the case's trajectory)");
  }
  if (const YAML::Node track = beacon["track"]) {
    r.fail(loc.child("track", YamlReader::line_of(track, loc.line)),
           "give the track or from: trajectory, not both");
  }
  if (const auto* hold = std::get_if<HoldTrajectory>(&tc.trajectory); hold && !hold->at) {
    r.fail(from_loc,
           "the trajectory holds where the antenna is: it has no direction for the beacon");
  }
  return true;
}

}  // namespace zenith::bench
