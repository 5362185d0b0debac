#include "bench/run/case_verdict.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace zenith::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A case's declared bus load counts as run when the bus carried at least this share of it.
constexpr double kDeclaredLoadShare = 0.9;

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

double value_of(const std::map<std::string, double>& m, std::string_view name) {
  const auto it = m.find(std::string(name));
  return it == m.end() ? kNaN : it->second;
}

/// A criterion's results: its bound, and its ratio to the OS floor when it has one. The OS
/// floor is measured over the whole case (`whole`), whatever the criterion's window.
void check(const Criterion& cr, const std::map<std::string, double>& m,
           const std::map<std::string, double>& whole, std::vector<CriterionResult>& out) {
  const double value = value_of(m, cr.metric);
  if (cr.bound != Criterion::Bound::kNone) {
    CriterionResult r;
    r.metric = cr.metric;
    r.req = cr.req;
    r.statistic = cr.over_draws;
    r.bound = cr.bound == Criterion::Bound::kMax ? "max" : "min";
    r.limit = cr.value;
    r.value = value;
    r.available = std::isfinite(r.value);
    r.passed = r.available &&
               (cr.bound == Criterion::Bound::kMax ? r.value <= cr.value : r.value >= cr.value);
    out.push_back(r);
  }
  if (cr.max_ratio_to_os) {
    CriterionResult r;
    r.metric = cr.metric;
    r.req = cr.req;
    r.statistic = cr.over_draws;
    r.against = "os";
    r.bound = "max_ratio_to_os";
    r.limit = *cr.max_ratio_to_os;
    r.own_value = value;
    r.other_value = value_of(whole, os_counterpart(cr.metric));
    r.value = r.own_value / r.other_value;
    r.available = std::isfinite(r.value);
    r.passed = r.available && r.value <= r.limit;
    out.push_back(r);
  }
}

/// The case's own criteria, in their order. Adds to `unjudged` the pointing criteria the plant's
/// truth gave nothing to judge on.
void check_stated_criteria(const TestCase& c, const Collected& d, const PlantFacts& facts,
                           const TargetOracle& target, std::vector<std::string>& unjudged,
                           CaseOutcome& out) {
  bool pointing_judged = false;
  // Criteria often share a window (a pass's RMS, maximum and tracking error): its metrics are
  // computed once. Keyed by the window's bounds in ns, as metrics_of takes them.
  std::vector<std::pair<std::pair<std::int64_t, std::int64_t>, std::map<std::string, double>>>
      by_window;
  by_window.reserve(c.criteria.size());  // no reallocation: the references handed out hold
  const auto window_metrics = [&](const Window& w) -> const std::map<std::string, double>& {
    const std::pair<std::int64_t, std::int64_t> key{to_ns(w.from_s), to_ns(w.to_s)};
    for (const auto& [k, m] : by_window) {
      if (k == key) return m;
    }
    by_window.emplace_back(key, metrics_of(d, facts, target, key.first, key.second));
    return by_window.back().second;
  };
  for (const Criterion& cr : c.criteria) {
    const std::map<std::string, double>& m = cr.window ? window_metrics(*cr.window) : out.metrics;
    check(cr, m, out.metrics, out.criteria);
    // The console's pointing figures: the first pointing criterion's window (none: no figure,
    // since a whole case's figure mixes in the slew from zenith).
    if (!pointing_judged && cr.metric.starts_with("pointing_error_")) {
      pointing_judged = true;
      out.pointing_window = cr.window;
      out.pointing_rms_deg = value_of(m, "pointing_error_rms_deg");
      out.pointing_max_deg = value_of(m, "pointing_error_max_deg");
    }
    // Pointing judged on nothing is no verdict: the plant's truth did not cover the window.
    if (is_sky_pointing_metric(cr.metric) && value_of(m, "targeted_samples") == 0) {
      const Window w = cr.window.value_or(Window{0.0, c.duration_s});
      unjudged.push_back(fmt::format("{} over [{}, {}] s: no truth sample with a target", cr.metric,
                                     w.from_s, w.to_s));
    }
  }
}

/// A criterion every case is judged on, `metric` at most 0 over the whole case, unless the case
/// states its own criterion on that metric.
void check_implied_zero(const TestCase& c, const char* metric, const char* req, CaseOutcome& out) {
  const bool stated = std::any_of(c.criteria.begin(), c.criteria.end(),
                                  [&](const Criterion& cr) { return cr.metric == metric; });
  if (stated) return;
  Criterion none;
  none.metric = metric;
  none.value = 0;
  none.req = req;
  check(none, out.metrics, out.metrics, out.criteria);
}

/// The load a case declares is its premise, not a criterion of the controller: a flood that
/// fell short makes the run no test of the case at all.
void check_declared_load(const TestCase& c, const CaseOutcome& out,
                         std::vector<std::string>& unjudged) {
  if (!(c.load.bus_load > 0.0)) return;
  const double got = value_of(out.metrics, "bus_load");
  if (!(got >= kDeclaredLoadShare * c.load.bus_load)) {
    unjudged.push_back(fmt::format(
        "the case's declared load did not run: bus load {:.3f} against the declared {:.2f} "
        "(at least {:.0f} % of it needed)",
        got, c.load.bus_load, kDeclaredLoadShare * 100));
  }
}

}  // namespace

void judge_case(const TestCase& c, const Collected& d, const PlantFacts& facts,
                const TargetOracle& target, std::vector<std::string> unjudged, CaseOutcome& out) {
  check_stated_criteria(c, d, facts, target, unjudged, out);
  // A controller that refuses the case's commands fails it, unless the case expects refusals.
  check_implied_zero(c, "commands_refused", "OPS-1", out);
  // Every case judges lost telemetry (TEL-1), stated or not: a controller that falls silent
  // fails whatever else the case looks at.
  check_implied_zero(c, "telemetry_lost", "TEL-1", out);
  // A station's lines answered with an error, or probes not refused as the protocol says, fail
  // every case with a station (OPS-3).
  if (c.rotctld && c.rotctld->station) check_implied_zero(c, "station_answers_wrong", "OPS-3", out);
  const bool all = std::all_of(out.criteria.begin(), out.criteria.end(),
                               [](const CriterionResult& r) { return r.passed; });
  out.verdict = all ? Verdict::kPass : Verdict::kFail;
  check_declared_load(c, out, unjudged);
  if (!unjudged.empty()) {
    out.verdict = Verdict::kError;
    out.error = unjudged.front();
    for (std::size_t i = 1; i < unjudged.size(); ++i) out.error += "; " + unjudged[i];
  }
}

}  // namespace zenith::bench
