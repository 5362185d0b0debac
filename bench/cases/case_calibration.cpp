#include "bench/cases/case_calibration.hpp"

namespace zenith::bench {

void read_calibration(const config::YamlReader& r, const case_yaml::Fields& f, TestCase& tc) {
  const config::YamlReader::Entry* e = f.find("calibration");
  if (e == nullptr) return;
  r.choice(e->value, e->loc, {"run"});
  // The bench gives the controller its calibration: the case cannot give one of its own too.
  if (tc.controller_config.node.IsMap() && tc.controller_config.node["calibration"]) {
    r.fail(e->loc, "controller.config has a calibration file too: give one or the other");
  }
  tc.calibration_run_line = e->loc.line;
}

}  // namespace zenith::bench
