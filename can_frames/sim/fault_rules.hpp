// How the built-in bus applies its fault rules to frames: which rules match a frame, and, for a
// rule with a probability below 1, whether it affects this one. The decision comes from a small
// PRNG owned by the rule and seeded from the rule's `seed`, drawn once per matching frame: the
// same frames in the same order with the same seed are affected the same way, so virtual-time
// runs stay reproducible. Nothing here allocates or throws.
#pragma once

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

}  // namespace zenith::can::sim
