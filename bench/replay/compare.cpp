#include "bench/replay/compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <utility>

namespace zenith::bench::replay {
namespace {

struct Values {
  std::optional<std::int64_t> recorded, replayed;
};

class Comparer {
 public:
  Comparer(const std::vector<ControllerCycle>& recorded,
           const std::vector<ControllerCycle>& replayed, Comparison& out)
      : recorded_(recorded), replayed_(replayed), out_(out) {}

  /// One signal at cycle k. `masked` values compare by equality (controlwords), others by
  /// |difference| against `tolerance`.
  void step(SignalDiff& s, std::size_t k, Values v, bool masked) {
    if (!v.recorded && !v.replayed) return;
    const auto cycle = static_cast<std::int64_t>(k);
    const std::int64_t recorded_ns = recorded_[k].sync_ns;
    if (!v.recorded || !v.replayed) {
      if (k + 1 == recorded_.size() || k + 1 == replayed_.size()) return;  // open last cycle
      ++s.missing_cycles;
      over(s, cycle, recorded_ns, 0, v);
      return;
    }
    const double diff = static_cast<double>(std::llabs(*v.recorded - *v.replayed));
    if (diff > s.max_abs_diff) {
      s.max_abs_diff = diff;
      s.at_cycle = cycle;
      s.at_recorded_ns = recorded_ns;
      s.recorded_at_max = v.recorded;
      s.replayed_at_max = v.replayed;
    }
    if (masked ? diff != 0 : diff > s.tolerance) over(s, cycle, recorded_ns, diff, v);
  }

 private:
  void over(SignalDiff& s, std::int64_t cycle, std::int64_t recorded_ns, double diff, Values v) {
    ++s.cycles_over_tolerance;
    if (!s.first_over_cycle) s.first_over_cycle = cycle;
    if (out_.first_divergent_cycle) return;  // cycles and signals come in order: first wins
    out_.first_divergent_cycle = cycle;
    out_.first_divergent_ns = recorded_ns;
    out_.first_divergent_signal = s.signal;
    out_.first_divergent_diff = diff;
    out_.first_divergent_recorded = v.recorded;
    out_.first_divergent_replayed = v.replayed;
  }

  const std::vector<ControllerCycle>& recorded_;
  const std::vector<ControllerCycle>& replayed_;
  Comparison& out_;
};

std::optional<std::int64_t> target(const ControllerCycle& c, std::size_t drive) {
  if (!c.drives[drive]) return std::nullopt;
  return c.drives[drive]->target_pu;
}

std::optional<std::int64_t> controlword(const ControllerCycle& c, std::size_t drive,
                                        std::uint16_t mask) {
  if (!c.drives[drive]) return std::nullopt;
  return c.drives[drive]->controlword & mask;
}

SignalDiff signal(std::string name, double tolerance) {
  SignalDiff s;
  s.signal = std::move(name);
  s.tolerance = tolerance;
  return s;
}

/// The log time of cycle k when only the replay has it: the replayed SYNC, moved to the log.
std::int64_t log_time_of(std::size_t k, const std::vector<ControllerCycle>& recorded,
                         const std::vector<ControllerCycle>& replayed) {
  if (k < recorded.size()) return recorded[k].sync_ns;
  if (recorded.empty() || k >= replayed.size()) return 0;
  return recorded.front().sync_ns + (replayed[k].sync_ns - replayed.front().sync_ns);
}

}  // namespace

std::int32_t Tolerances::target_pu_of(int leg) const {
  return drive_target_pu.at(static_cast<std::size_t>(leg - 1)).value_or(target_pu);
}

std::uint16_t Tolerances::controlword_mask_of(int leg) const {
  return drive_controlword_mask.at(static_cast<std::size_t>(leg - 1)).value_or(controlword_mask);
}

Comparison compare(const std::vector<ControllerCycle>& recorded,
                   const std::vector<ControllerCycle>& replayed, const Tolerances& tolerances) {
  Comparison out;
  out.tolerances = tolerances;
  out.recorded_cycles = recorded.size();
  out.replayed_cycles = replayed.size();
  out.compared_cycles = std::min(recorded.size(), replayed.size());

  out.signals.push_back(signal("sync.time_ns", static_cast<double>(tolerances.sync_period_ns)));
  for (int leg = 1; leg <= can::kLegCount; ++leg) {
    out.signals.push_back(signal(fmt::format("drive{}.target_pu", leg),
                                 static_cast<double>(tolerances.target_pu_of(leg))));
    SignalDiff cw = signal(fmt::format("drive{}.controlword", leg), 0);
    cw.mask = tolerances.controlword_mask_of(leg);
    out.signals.push_back(std::move(cw));
  }

  Comparer comparer(recorded, replayed, out);
  for (std::size_t k = 0; k < out.compared_cycles; ++k) {
    const ControllerCycle& rec = recorded[k];
    const ControllerCycle& rep = replayed[k];
    comparer.step(out.signals[0], k,
                  {rec.sync_ns - recorded.front().sync_ns, rep.sync_ns - replayed.front().sync_ns},
                  false);
    for (std::size_t d = 0; d < can::kLegCount; ++d) {
      comparer.step(out.signals[1 + 2 * d], k, {target(rec, d), target(rep, d)}, false);
      const std::uint16_t mask = out.signals[2 + 2 * d].mask;
      comparer.step(out.signals[2 + 2 * d], k,
                    {controlword(rec, d, mask), controlword(rep, d, mask)}, true);
    }
  }

  const std::size_t count_diff = recorded.size() > replayed.size()
                                     ? recorded.size() - replayed.size()
                                     : replayed.size() - recorded.size();
  if (count_diff > tolerances.cycle_count_slack && !out.first_divergent_cycle) {
    out.first_divergent_cycle = static_cast<std::int64_t>(out.compared_cycles);
    out.first_divergent_ns = log_time_of(out.compared_cycles, recorded, replayed);
    out.first_divergent_signal = "cycles";
    out.first_divergent_diff = static_cast<double>(count_diff);
    out.first_divergent_recorded = static_cast<std::int64_t>(recorded.size());
    out.first_divergent_replayed = static_cast<std::int64_t>(replayed.size());
  }
  out.agree = !out.first_divergent_cycle.has_value();
  return out;
}

}  // namespace zenith::bench::replay
