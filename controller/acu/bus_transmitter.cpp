#include "controller/acu/bus_transmitter.hpp"

#include <algorithm>

namespace zenith::ctl {
namespace {

bool same_frame(const can::CanFrame& a, const can::CanFrame& b) noexcept {
  if (a.id != b.id || a.len != b.len || a.flags != b.flags) return false;
  const std::size_t n = std::min<std::size_t>(a.len, 8);
  return std::equal(a.data.begin(), a.data.begin() + static_cast<std::ptrdiff_t>(n),
                    b.data.begin());
}

}  // namespace

BusTransmitter::BusTransmitter(can::Bus& bus, std::size_t window) noexcept
    : bus_(bus), window_(std::min(window, kMaxWindow)), abort_supported_(bus.can_abort()) {}

std::size_t BusTransmitter::limit() const noexcept {
  // Where a better frame can withdraw the others, more of them in the controller cost a SYNC
  // nothing, and save the round trips of an echo each.
  return abort_supported_ ? kMaxWindow : window_;
}

bool BusTransmitter::fits_behind_unconfirmed(const can::CanFrame& frame) const noexcept {
  const std::uint32_t key = arbitration_key(frame);
  for (std::size_t i = 0; i < in_flight_count_; ++i) {
    if (arbitration_key(in_flight_[i].frame) > key) return false;
  }
  return true;
}

bool BusTransmitter::send(const can::CanFrame& frame) noexcept {
  switch (queue_.push(frame)) {
    case TxQueue::Push::kFull:
      ++counters_.failed;
      return false;
    case TxQueue::Push::kSuperseded:
      ++counters_.superseded;
      break;
    case TxQueue::Push::kQueued:
      break;
  }
  counters_.waiting_peak = std::max(counters_.waiting_peak, queue_.size());
  pump();
  return true;
}

void BusTransmitter::pump() noexcept {
  const std::int64_t now_ns = bus_.clock().now_ns();
  if (abort_requested_ && now_ns - abort_requested_ns_ > kArbitrationProofNs) {
    // What was handed over before the request and did not come back was not waiting: it was
    // on the wire (and has echoed by now) or lost. (Frames handed after it were not asked for.)
    std::size_t gone = 0;
    while (gone < in_flight_count_ && in_flight_[gone].seq < abort_seq_) ++gone;
    counters_.echo_lost += gone;
    release(gone);
    abort_requested_ = false;
  }
  std::size_t expired = 0;
  while (expired < in_flight_count_ && now_ns - in_flight_[expired].handed_ns >= kEchoTimeoutNs) {
    ++expired;
  }
  if (expired > 0 && !abort_requested_) {
    // Starved or lost? Where the bus can withdraw frames, it tells: a starved one comes back.
    if (abort_supported_) request_abort(now_ns);
    if (!abort_supported_) {
      counters_.echo_lost += expired;
      release(expired);
    }
  }
  // In the FIFO below, only behind frames it does not beat: the controller's order stays the
  // priority order.
  while (!queue_.empty() && (window_ == 0 || (in_flight_count_ < limit() &&
                                              fits_behind_unconfirmed(queue_.front())))) {
    const can::CanFrame frame = queue_.front();
    const can::BusStatus st = bus_.send(frame);
    if (st == can::BusStatus::kBufferFull) break;  // stays first; the next pump tries again
    queue_.pop_front();
    if (st != can::BusStatus::kOk) {
      ++counters_.failed;
      continue;
    }
    ++counters_.sent;
    if (window_ > 0) in_flight_[in_flight_count_++] = InFlight{frame, now_ns, next_seq_};
    ++next_seq_;
  }
  abort_if_inverted(now_ns);
}

void BusTransmitter::request_abort(std::int64_t now_ns) noexcept {
  abort_seq_ = next_seq_;
  abort_requested_ = bus_.abort_pending();
  abort_supported_ = abort_requested_;  // refused: the bus cannot, after all
  abort_requested_ns_ = now_ns;
}

void BusTransmitter::abort_if_inverted(std::int64_t now_ns) noexcept {
  if (queue_.empty() || in_flight_count_ == 0 || !abort_supported_ || abort_requested_) return;
  if (!fits_behind_unconfirmed(queue_.front())) request_abort(now_ns);
}

void BusTransmitter::release(std::size_t count) noexcept {
  count = std::min(count, in_flight_count_);
  std::copy(in_flight_.begin() + static_cast<std::ptrdiff_t>(count),
            in_flight_.begin() + static_cast<std::ptrdiff_t>(in_flight_count_), in_flight_.begin());
  in_flight_count_ -= count;
  if (in_flight_count_ == 0) abort_requested_ = false;
}

void BusTransmitter::remove(std::size_t index) noexcept {
  std::copy(in_flight_.begin() + static_cast<std::ptrdiff_t>(index + 1),
            in_flight_.begin() + static_cast<std::ptrdiff_t>(in_flight_count_),
            in_flight_.begin() + static_cast<std::ptrdiff_t>(index));
  --in_flight_count_;
  if (in_flight_count_ == 0) abort_requested_ = false;
}

void BusTransmitter::on_own_frame(const can::TimedFrame& echo) noexcept {
  std::size_t i = 0;
  while (i < in_flight_count_ && !same_frame(in_flight_[i].frame, echo.frame)) ++i;
  if (echo.aborted) {
    // Withdrawn unsent (even if given up on meanwhile: it never went out): it goes again,
    // after what beat it, unless a newer value replaced it.
    ++counters_.aborted;
    if (i < in_flight_count_) remove(i);
    if (queue_.push_again(echo.frame) == TxQueue::Push::kSuperseded) ++counters_.superseded;
  } else if (i < in_flight_count_) {
    // The bus sends our frames in the order handed over: older ones are not coming any more.
    counters_.echo_lost += i;
    release(i + 1);
  } else {
    return;  // given up on earlier, and sent after all: nothing to release
  }
  pump();
}

void BusTransmitter::on_other_frame(const can::TimedFrame& f) noexcept {
  if (in_flight_count_ == 0 || (f.frame.flags & can::kFlagError)) return;
  const InFlight& oldest = in_flight_[0];
  // It won arbitration although ours, waiting since before it started, had the better key:
  // ours was not in the controller any more.
  if (arbitration_key(f.frame) > arbitration_key(oldest.frame) &&
      f.t_ns - oldest.handed_ns > kArbitrationProofNs) {
    ++counters_.echo_lost;
    release(1);
    pump();
  }
}

void BusTransmitter::poll() noexcept { pump(); }

std::int64_t BusTransmitter::next_timeout_ns() const noexcept {
  if (in_flight_count_ == 0) return kNever;
  if (abort_requested_) return abort_requested_ns_ + kArbitrationProofNs + 1;
  if (queue_.empty()) return kNever;
  return in_flight_[0].handed_ns + kEchoTimeoutNs;
}

void BusTransmitter::flush() noexcept {
  while (!queue_.empty()) {
    const can::BusStatus st = bus_.send(queue_.front());
    queue_.pop_front();
    if (st == can::BusStatus::kOk) {
      ++counters_.sent;
    } else {
      ++counters_.failed;
    }
  }
  in_flight_count_ = 0;
  abort_requested_ = false;
}

}  // namespace zenith::ctl
