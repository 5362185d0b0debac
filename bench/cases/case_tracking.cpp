#include "bench/cases/case_tracking.hpp"

#include <fmt/format.h>

namespace zenith::bench {

using case_yaml::Entry;
using case_yaml::Fields;
using config::Loc;
using config::YamlReader;

namespace {

constexpr double kMaxCentrePeriodS = 600.0;

// Whether the case's plant runs the tracking receiver (any of its RF sections).
bool plant_has_receiver(const TestCase& tc) {
  const YAML::Node& p = tc.plant.node;
  return p.IsMap() && (p["antenna"] || p["beacon"] || p["receiver"]);
}

}  // namespace

double default_centre_period_s(std::string_view mode) noexcept {
  if (mode == "conical") return 2.0;
  if (mode == "cross") return 8.0;
  return 0.0;
}

bool is_beacon_metric(std::string_view metric) noexcept {
  return metric.starts_with("beacon_") || metric == "acquisition_s" || metric == "recovery_s" ||
         metric == "offset_estimate_error_rms_deg";
}

void read_tracking(const YamlReader& r, const Fields& f, TestCase& tc) {
  const Entry* e = f.find("tracking");
  if (e == nullptr) return check_tracking_needs(r, tc);
  const Fields tf(r, e->value, e->loc, {"mode", "at_s", "centre_period_s"});
  CaseTracking t;
  t.line = e->loc.line;
  const Entry& mode = tf.require("mode");
  t.mode = r.choice(mode.value, mode.loc, {"program", "conical", "cross", "step"});
  t.at_s = tc.start_s;
  if (const Entry* a = tf.find("at_s")) {
    t.at_s = r.number(a->value, a->loc);
    if (t.at_s < 0.0 || t.at_s >= tc.duration_s) {
      r.expected(a->value, a->loc, fmt::format("a time in [0, duration_s = {})", tc.duration_s));
    }
  }
  t.centre_period_s = default_centre_period_s(t.mode);
  if (const Entry* c = tf.find("centre_period_s")) {
    t.centre_period_s = r.number_in(c->value, c->loc, 0.0, kMaxCentrePeriodS);
  }
  tc.tracking = t;
  check_tracking_needs(r, tc);
}

void check_tracking_needs(const YamlReader& r, const TestCase& tc) {
  if (plant_has_receiver(tc)) return;
  constexpr std::string_view kWhy =
      "needs the plant's tracking receiver (plant: antenna:, beacon:, receiver:; "
      "docs/plant-rf.md)";
  if (tc.tracking) r.fail(Loc{tc.tracking->line, "tracking"}, std::string(kWhy));
  for (std::size_t i = 0; i < tc.criteria.size(); ++i) {
    if (!is_beacon_metric(tc.criteria[i].metric)) continue;
    r.fail(Loc{tc.criteria[i].line, fmt::format("criteria[{}].metric", i)},
           fmt::format("{} {}", tc.criteria[i].metric, kWhy));
  }
}

}  // namespace zenith::bench
