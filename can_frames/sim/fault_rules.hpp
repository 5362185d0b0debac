// How the built-in bus applies its fault rules to frames: which rules match a frame, and, for a
// rule with a probability below 1, whether it affects this one. The decision comes from a small
// PRNG owned by the rule and seeded from the rule's `seed`, drawn once per matching frame: the
// same frames in the same order with the same seed are affected the same way, so virtual-time
// runs stay reproducible. Nothing here allocates or throws.
#pragma once

#include <algorithm>
#include <cstdint>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/sim/wire_protocol.hpp"

namespace zenith::can::sim {

/// splitmix64 (Steele, Lea, Flood 2014): 64 bits of state, every seed (0 included) is good.
class FaultRng {
 public:
  explicit FaultRng(std::uint64_t seed = 0) noexcept : state_(seed) {}
  std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// True with probability ppm / 1e6; draws once unless ppm is 0 or 1e6 (or more).
  bool chance_ppm(std::uint32_t ppm) noexcept {
    if (ppm >= kProbabilityPpmAll) return true;
    if (ppm == 0) return false;
    // The remainder's bias is (2^64 mod 1e6) / 2^64, about 3e-14: none worth the name.
    return next() % kProbabilityPpmAll < ppm;
  }

 private:
  std::uint64_t state_;
};

/// A fault rule as the daemon holds it: the rule, how many frames it has affected, its random
/// stream, and (error-frame) whether it has fired.
struct ActiveFault {
  ActiveFault() noexcept = default;
  explicit ActiveFault(const FaultRule& r) noexcept : rule(r), rng(r.seed) {}

  /// For a frame-acting rule: whether it acts on `frame`, arbitrated at bus time `now`. A frame
  /// matches when `now` is in [start_ns, end_ns), its identifier passes the filter, the rule has
  /// affected fewer than max_count frames (0: no limit), and (delay) it has not been delayed
  /// already. A matching frame is affected with probability probability_ppm / 1e6, decided by
  /// the rule's PRNG; only affected frames count towards max_count.
  bool affects(const CanFrame& frame, std::int64_t now, bool already_delayed) noexcept {
    if (!acts_on_frames(rule.action)) return false;
    if (now < rule.start_ns || now >= rule.end_ns) return false;
    if ((frame.id & rule.filter_mask) != (rule.filter_id & rule.filter_mask)) return false;
    if (rule.max_count != 0 && affected >= rule.max_count) return false;
    if (rule.action == FaultAction::kDelay && already_delayed) return false;
    if (!rng.chance_ppm(rule.probability_ppm)) return false;
    ++affected;
    return true;
  }

  FaultRule rule;
  std::uint32_t affected = 0;  ///< frames the rule acted on
  bool error_frame_done = false;
  FaultRng rng;
};

/// The frame an error-frame rule puts on the bus: CAN_ERR_BUSERROR, as candump shows it.
inline CanFrame bus_error_frame() noexcept {
  CanFrame ef;
  ef.id = 0x080;
  ef.flags = kFlagError;
  ef.len = 8;
  return ef;
}

/// True (once per rule) when an error-frame rule in [begin, end) is due at `now`.
template <typename It>
bool take_due_error_frame(It begin, It end, std::int64_t now) noexcept {
  for (It it = begin; it != end; ++it) {
    ActiveFault& active = *it;
    if (active.rule.action == FaultAction::kErrorFrame && !active.error_frame_done &&
        active.rule.start_ns <= now) {
      active.error_frame_done = true;
      return true;
    }
  }
  return false;
}

/// The next instant after `now` at which a timed rule in [begin, end) changes the bus (a
/// babbling node, an error frame or a bus-off starting; a bus-off ending), or INT64_MAX.
template <typename It>
std::int64_t next_fault_change_ns(It begin, It end, std::int64_t now) noexcept {
  std::int64_t t = INT64_MAX;
  for (It it = begin; it != end; ++it) {
    const FaultRule& f = it->rule;
    if (f.start_ns > now &&
        (f.action == FaultAction::kBabble || f.action == FaultAction::kErrorFrame ||
         f.action == FaultAction::kBusOff)) {
      t = std::min(t, f.start_ns);
    }
    if (f.action == FaultAction::kBusOff && f.end_ns > now && f.start_ns <= now)
      t = std::min(t, f.end_ns);
  }
  return t;
}

/// What the frame-acting rules do to a frame about to go on the wire at `now`.
struct FrameFaults {
  bool drop = false;           ///< it occupies the bus but reaches nobody
  std::int64_t delay_ns = -1;  ///< >= 0: held back this long instead (not transmitted now)
};

/// Applies the rules in [begin, end) to `frame` in the order they were added: corrupts it in
/// place, marks it dropped, or stops at the first delay. Each matching rule with a probability
/// draws from its own PRNG here, once per frame, so runs stay reproducible.
template <typename It>
FrameFaults apply_frame_faults(It begin, It end, CanFrame& frame, std::int64_t now,
                               bool already_delayed) noexcept {
  FrameFaults out;
  for (It it = begin; it != end; ++it) {
    ActiveFault& active = *it;
    const FaultRule& f = active.rule;
    if (!active.affects(frame, now, already_delayed)) continue;
    if (f.action == FaultAction::kDelay) {
      out.delay_ns = f.value;
      return out;
    }
    if (f.action == FaultAction::kDrop) out.drop = true;
    if (f.action == FaultAction::kCorrupt && f.byte_index < 8) {
      frame.data[f.byte_index] ^= static_cast<std::uint8_t>(f.value);
    }
  }
  return out;
}

}  // namespace zenith::can::sim
