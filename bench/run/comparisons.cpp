#include "bench/run/comparisons.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zenith::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::ptrdiff_t index_of(const std::vector<TestCase>& cases, const std::string& name) {
  const auto it =
      std::find_if(cases.begin(), cases.end(), [&](const TestCase& c) { return c.name == name; });
  return it == cases.end() ? -1 : it - cases.begin();
}

Window window_of(const Comparison& cmp, const TestCase& c) {
  return cmp.window.value_or(Window{0.0, c.duration_s});
}

bool same(const Window& a, const Window& b) { return a.from_s == b.from_s && a.to_s == b.to_s; }

void add_window(std::vector<Window>& list, const Window& w) {
  if (std::none_of(list.begin(), list.end(), [&](const Window& x) { return same(x, w); })) {
    list.push_back(w);
  }
}

double metric_over(const CaseOutcome& o, const Window& w, const std::string& metric) {
  for (const auto& [win, m] : o.windows) {
    if (!same(win, w)) continue;
    const auto it = m.find(metric);
    return it == m.end() ? kNaN : it->second;
  }
  return kNaN;
}

}  // namespace

std::vector<std::vector<Window>> comparison_windows(const std::vector<TestCase>& cases) {
  std::vector<std::vector<Window>> out(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    for (const Comparison& cmp : cases[i].comparisons) {
      add_window(out[i], window_of(cmp, cases[i]));
      const auto j = index_of(cases, cmp.against);
      if (j >= 0) add_window(out[static_cast<std::size_t>(j)], window_of(cmp, cases[i]));
    }
  }
  return out;
}

std::vector<std::string> missing_references(const std::vector<TestCase>& cases) {
  std::vector<std::string> out;
  for (const TestCase& c : cases) {
    for (const Comparison& cmp : c.comparisons) {
      if (index_of(cases, cmp.against) < 0 &&
          std::find(out.begin(), out.end(), cmp.against) == out.end()) {
        out.push_back(cmp.against);
      }
    }
  }
  return out;
}

void apply_comparisons(const std::vector<TestCase>& cases, std::vector<CaseOutcome>& outcomes) {
  for (std::size_t i = 0; i < cases.size(); ++i) {
    CaseOutcome& own = outcomes[i];
    if (own.verdict == Verdict::kSkipped) continue;  // not run: nothing to compare
    for (const Comparison& cmp : cases[i].comparisons) {
      const Window w = window_of(cmp, cases[i]);
      const auto j = index_of(cases, cmp.against);
      CriterionResult r;
      r.metric = cmp.metric;
      r.req = cmp.req;
      r.statistic = cmp.over_draws;
      r.against = cmp.against;
      r.bound = cmp.bound == Criterion::Bound::kMax ? "max_ratio" : "min_ratio";
      r.limit = cmp.ratio;
      r.own_value = metric_over(own, w, cmp.metric);
      r.other_value =
          j >= 0 ? metric_over(outcomes[static_cast<std::size_t>(j)], w, cmp.metric) : kNaN;
      r.value = r.own_value / r.other_value;
      r.available = std::isfinite(r.value);
      r.passed = r.available && (cmp.bound == Criterion::Bound::kMax ? r.value <= cmp.ratio
                                                                     : r.value >= cmp.ratio);
      own.criteria.push_back(r);
      if (!r.passed && own.verdict == Verdict::kPass) own.verdict = Verdict::kFail;
    }
  }
}

}  // namespace zenith::bench
