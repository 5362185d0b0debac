// The built-in bus's arbitration (bus_arbiter.hpp).
#include "can_frames/sim/bus_arbiter.hpp"

#include "can_frames/sim/frame_timing.hpp"

namespace zenith::can::sim {

BusArbiter::BusArbiter(std::span<ActiveFault> faults, std::int64_t now_ns,
                       std::int64_t bitrate_bps) noexcept
    : faults_(faults), now_ns_(now_ns), bitrate_bps_(bitrate_bps) {
  for (const ActiveFault& active : faults_) {
    const FaultRule& f = active.rule;
    if (f.action == FaultAction::kBusOff && f.start_ns <= now_ns && now_ns < f.end_ns)
      bus_off_ = true;
  }
}

BusTransmission BusArbiter::transmission(const CanFrame& frame, bool drop) const noexcept {
  const int bits = frame_bits(frame);
  return {frame, bits, bits_to_ns(bits, bitrate_bps_), drop};
}

std::optional<BusTransmission> BusArbiter::take_error_frame() noexcept {
  if (!take_due_error_frame(faults_.begin(), faults_.end(), now_ns_)) return std::nullopt;
  return transmission(bus_error_frame(), false);
}

bool BusArbiter::better(const BusCandidate& c) const noexcept {
  if (!best_) return true;
  const int a = arbitration_key(c.frame), b = arbitration_key(best_->frame);
  if (a != b) return a < b;
  if (c.name != best_->name) return c.name < best_->name;
  return c.client_id < best_->client_id;
}

BusArbiter::Offer BusArbiter::offer(const BusCandidate& c) noexcept {
  if (c.ready_ns > now_ns_) return Offer::kNotDue;
  if (bus_off_) return Offer::kLost;
  if (!better(c)) return Offer::kBeaten;
  best_ = c;
  return Offer::kLeads;
}

BusDecision BusArbiter::decide(bool participants) noexcept {
  BusDecision d;
  if (bus_off_) return d;
  for (const ActiveFault& active : faults_) {
    const FaultRule& f = active.rule;
    if (f.action != FaultAction::kBabble || f.start_ns > now_ns_ || now_ns_ >= f.end_ns ||
        !participants)
      continue;
    // The babbling node's frames are not anybody's; they occupy the bus.
    const BusCandidate babble{f.frame, now_ns_, 0, {}, false};
    if (better(babble)) {
      best_ = babble;
      d.babble = true;
    }
  }
  if (!best_) return d;
  CanFrame frame = best_->frame;
  const FrameFaults faults =
      apply_frame_faults(faults_.begin(), faults_.end(), frame, now_ns_, best_->delayed);
  d.transmission = transmission(frame, faults.drop);
  if (faults.delay_ns >= 0) {
    d.outcome = BusDecision::Outcome::kHold;
    d.hold_until_ns = now_ns_ + faults.delay_ns;
  } else {
    d.outcome = BusDecision::Outcome::kTransmit;
  }
  return d;
}

}  // namespace zenith::can::sim
