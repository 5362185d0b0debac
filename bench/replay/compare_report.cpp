// to_json and describe: the Comparison for summary files and for the console.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "bench/replay/compare.hpp"

namespace zenith::bench::replay {
namespace {

enum class Kind { kTime, kTarget, kControlword, kCycles };

Kind kind_of(std::string_view signal) {
  if (signal == "cycles") return Kind::kCycles;
  if (signal.ends_with(".controlword")) return Kind::kControlword;
  if (signal.ends_with(".target_pu")) return Kind::kTarget;
  return Kind::kTime;
}

nlohmann::json optional_json(const std::optional<std::int64_t>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

/// "1830 pu", "212.0 µs".
std::string amount(Kind kind, double v) {
  if (kind == Kind::kTime) return fmt::format("{:.1f} µs", v / 1e3);
  return fmt::format("{:.0f} pu", v);
}

/// "1 cycle", "2 cycles".
std::string cycles_text(std::size_t n) { return fmt::format("{} cycle{}", n, n == 1 ? "" : "s"); }

std::string value_text(Kind kind, std::int64_t v) {
  switch (kind) {
    case Kind::kControlword:
      return fmt::format("0x{:04X}", v);
    case Kind::kTime:
      return fmt::format("{:.3f} ms", static_cast<double>(v) / 1e6);
    default:
      return fmt::format("{}", v);
  }
}

const SignalDiff* find_signal(const Comparison& c, std::string_view name) {
  for (const SignalDiff& s : c.signals) {
    if (s.signal == name) return &s;
  }
  return nullptr;
}

std::string seconds(std::int64_t ns) {
  return fmt::format("{:.3f} s", static_cast<double>(ns) / 1e9);
}

std::string first_divergence_text(const Comparison& c) {
  const Kind kind = kind_of(c.first_divergent_signal);
  const std::string& name = c.first_divergent_signal;
  const auto& rec = c.first_divergent_recorded;
  const auto& rep = c.first_divergent_replayed;
  const SignalDiff* s = find_signal(c, name);
  std::string what;
  if (kind == Kind::kCycles) {
    what = fmt::format("the log has {} cycles, the replay {} (slack {})", c.recorded_cycles,
                       c.replayed_cycles, c.tolerances.cycle_count_slack);
  } else if (!rec || !rep) {
    what = rec ? fmt::format("{} missing in the replay (recorded {})", name, value_text(kind, *rec))
               : fmt::format("{} missing in the log (replayed {})", name,
                             value_text(kind, rep.value_or(0)));
  } else if (kind == Kind::kControlword) {
    what = fmt::format("{} differs: recorded {}, replayed {} (mask 0x{:04X})", name,
                       value_text(kind, *rec), value_text(kind, *rep), s ? s->mask : 0xFFFF);
  } else {
    what = fmt::format("{} differs by {} (tolerance {}): recorded {}, replayed {}", name,
                       amount(kind, c.first_divergent_diff), amount(kind, s ? s->tolerance : 0),
                       value_text(kind, *rec), value_text(kind, *rep));
  }
  return fmt::format("first divergence at cycle {} ({} in the log): {}", *c.first_divergent_cycle,
                     seconds(c.first_divergent_ns), what);
}

/// "drive2.target_pu: largest 1830 pu at cycle 600 (6.000 s), 488 cycles over, 2 missing".
std::string signal_text(const SignalDiff& s) {
  const Kind kind = kind_of(s.signal);
  std::string text = s.signal + ":";
  if (s.at_cycle >= 0) {
    text += kind == Kind::kControlword
                ? fmt::format(" {} vs {}", value_text(kind, s.recorded_at_max.value_or(0)),
                              value_text(kind, s.replayed_at_max.value_or(0)))
                : fmt::format(" largest {}", amount(kind, s.max_abs_diff));
    text += fmt::format(" at cycle {} ({})", s.at_cycle, seconds(s.at_recorded_ns));
  }
  if (s.cycles_over_tolerance > 0) {
    text += fmt::format(", {} over tolerance", cycles_text(s.cycles_over_tolerance));
    if (s.missing_cycles > 0) text += fmt::format(" ({} missing on one side)", s.missing_cycles);
  }
  return text;
}

}  // namespace

std::string to_json(const Comparison& c) {
  nlohmann::json j;
  j["agree"] = c.agree;
  j["recorded_cycles"] = c.recorded_cycles;
  j["replayed_cycles"] = c.replayed_cycles;
  j["compared_cycles"] = c.compared_cycles;
  if (c.first_divergent_cycle) {
    j["first_divergence"] = {{"cycle", *c.first_divergent_cycle},
                             {"recorded_ns", c.first_divergent_ns},
                             {"signal", c.first_divergent_signal},
                             {"diff", c.first_divergent_diff},
                             {"recorded", optional_json(c.first_divergent_recorded)},
                             {"replayed", optional_json(c.first_divergent_replayed)}};
  } else {
    j["first_divergence"] = nullptr;
  }
  nlohmann::json signals = nlohmann::json::array();
  for (const SignalDiff& s : c.signals) {
    nlohmann::json o = {
        {"signal", s.signal},
        {"max_abs_diff", s.max_abs_diff},
        {"at_cycle", s.at_cycle >= 0 ? nlohmann::json(s.at_cycle) : nlohmann::json(nullptr)},
        {"at_recorded_ns", s.at_recorded_ns},
        {"cycles_over_tolerance", s.cycles_over_tolerance},
        {"missing_cycles", s.missing_cycles},
        {"first_over_cycle", optional_json(s.first_over_cycle)},
        {"recorded_at_max", optional_json(s.recorded_at_max)},
        {"replayed_at_max", optional_json(s.replayed_at_max)}};
    if (kind_of(s.signal) == Kind::kControlword) {
      o["mask"] = s.mask;
    } else {
      o["tolerance"] = s.tolerance;
    }
    signals.push_back(std::move(o));
  }
  j["signals"] = std::move(signals);
  const Tolerances& t = c.tolerances;
  j["tolerances"] = {{"target_pu", t.target_pu},
                     {"controlword_mask", t.controlword_mask},
                     {"sync_ns", t.sync_period_ns},
                     {"cycles", t.cycle_count_slack}};
  for (int leg = 1; leg <= can::kLegCount; ++leg) {
    const auto i = static_cast<std::size_t>(leg - 1);
    if (t.drive_target_pu[i]) {
      j["tolerances"][fmt::format("drive{}.target_pu", leg)] = *t.drive_target_pu[i];
    }
    if (t.drive_controlword_mask[i]) {
      j["tolerances"][fmt::format("drive{}.controlword_mask", leg)] = *t.drive_controlword_mask[i];
    }
  }
  return j.dump();
}

std::string describe(const Comparison& c) {
  std::string text;
  if (c.agree) {
    text = c.compared_cycles == 0
               ? "no controller cycles to compare (no SYNC on one side or both)"
               : fmt::format("outputs agree over {}", cycles_text(c.compared_cycles));
    if (c.recorded_cycles != c.replayed_cycles) {
      text += fmt::format(" (the log has {}, the replay {}: within the slack of {} at the end)",
                          c.recorded_cycles, c.replayed_cycles, c.tolerances.cycle_count_slack);
    }
  } else {
    text = first_divergence_text(c);
  }
  // Every signal that differed at all, within tolerance or not: a replay that agrees only
  // thanks to its tolerances should say by how much.
  std::string details;
  for (const SignalDiff& s : c.signals) {
    if (s.at_cycle < 0 && s.cycles_over_tolerance == 0) continue;
    details += (details.empty() ? "" : "; ") + signal_text(s);
  }
  if (!details.empty()) text += "; " + details;
  if (!c.agree) {
    text += fmt::format("; {} compared (log {}, replay {})", cycles_text(c.compared_cycles),
                        c.recorded_cycles, c.replayed_cycles);
  }
  return text + ".";
}

}  // namespace zenith::bench::replay
