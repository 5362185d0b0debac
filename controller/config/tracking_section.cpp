// tracking: the tracking mode and its parameters. The keys, units and ranges are the table of
// controller/tracking/tracking_params.hpp; an absent section leaves program track alone.
#include "controller/config/acu_sections.hpp"
#include "controller/tracking/tracking_params.hpp"

namespace zenith::ctl::acu_yaml {

void read_tracking(const Fields& f, const Entry& section, tracking::TrackingConfig& t) {
  const YamlReader& r = f.reader();
  std::vector<Fields::Field> fields = {Fields::custom("mode", [&](const Entry& e) {
    t.mode = *tracking::parse_tracking_mode(
        r.choice(e.value, e.loc, {"program", "conical", "cross", "step"}));
  })};
  for (Fields::Field& scalar : f.params(tracking::params::tracking_params(), t)) {
    fields.push_back(std::move(scalar));
  }
  f.read(section, fields);
}

}  // namespace zenith::ctl::acu_yaml
