// A test double of can::Bus for one node's transmissions: the frames sent wait in a FIFO, as in
// both real backends; the test decides when the head wins the bus (transmit_head) and the echo
// comes back through receive(). abort_pending withdraws the waiting frames as the built-in bus
// does (or refuses, as SocketCAN, with set_abort_supported(false)). Time is the test's.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "can_frames/bus/bus.hpp"

namespace zenith::ctl::testing {

class FifoTestBus final : public can::Bus {
 public:
  FifoTestBus() { on_bus_.reserve(4096); }  // no allocation on the transmit path after this

  can::BusStatus send(const can::CanFrame& frame) noexcept override {
    if (waiting_.size() >= capacity_) return can::BusStatus::kBufferFull;
    waiting_.push_back(frame);
    ++sent_;
    return can::BusStatus::kOk;
  }
  can::BusStatus receive(can::TimedFrame& out, std::int64_t) noexcept override {
    if (echoes_.empty()) return can::BusStatus::kTimeout;
    out = echoes_.front();
    echoes_.pop_front();
    return can::BusStatus::kOk;
  }
  bool abort_pending() noexcept override {
    if (!abort_supported_) return false;
    ++aborts_;
    for (std::size_t i = 0; i < waiting_.size(); ++i) {
      echoes_.push_back({waiting_[i], clock_.t_ns, true, true});
    }
    waiting_.clear();
    return true;
  }
  bool can_abort() const noexcept override { return abort_supported_; }
  can::BusStatus set_filters(std::span<const can::CanFilter>) noexcept override {
    return can::BusStatus::kOk;
  }
  can::BusStats stats() const noexcept override { return {}; }
  can::Clock& clock() noexcept override { return clock_; }
  const std::string& uri() const noexcept override { return uri_; }

  // ---- the test's side ----
  /// The node's oldest waiting frame wins the bus and ends at t_ns: it leaves the FIFO and its
  /// echo queues for receive() (unless `lost`: a frame the bus dropped echoes nowhere).
  can::CanFrame transmit_head(std::int64_t t_ns, bool lost = false) {
    const can::CanFrame f = waiting_.front();
    waiting_.pop_front();
    if (!lost) echoes_.push_back({f, t_ns, true, false});
    on_bus_.push_back(f);
    return f;
  }
  /// The next echo or aborted frame, as the loop reads it (false: none).
  bool next_echo(can::TimedFrame& out) { return receive(out, 0) == can::BusStatus::kOk; }
  std::size_t waiting() const { return waiting_.size(); }
  const can::CanFrame& waiting_at(std::size_t i) const { return waiting_[i]; }
  const std::vector<can::CanFrame>& on_bus() const { return on_bus_; }
  void set_time(std::int64_t t_ns) { clock_.t_ns = t_ns; }
  /// Before the transmitter is made (it asks can_abort() then).
  void set_abort_supported(bool on) { abort_supported_ = on; }
  void set_capacity(std::size_t frames) { capacity_ = frames; }
  std::uint64_t sent() const { return sent_; }
  int aborts() const { return aborts_; }

 private:
  struct ManualClock final : can::Clock {
    std::int64_t now_ns() noexcept override { return t_ns; }
    can::BusStatus sleep_until(std::int64_t t) noexcept override {
      if (t > t_ns) t_ns = t;
      return can::BusStatus::kOk;
    }
    std::int64_t t_ns = 0;
  };
  ManualClock clock_;
  /// A fixed FIFO (no allocation).
  template <typename T>
  struct Ring {
    std::array<T, 256> items{};
    std::size_t head = 0, count = 0;
    bool empty() const { return count == 0; }
    std::size_t size() const { return count; }
    void push_back(const T& v) { items[(head + count++) % items.size()] = v; }
    const T& front() const { return items[head]; }
    void pop_front() {
      head = (head + 1) % items.size();
      --count;
    }
    void clear() { head = count = 0; }
    const T& operator[](std::size_t i) const { return items[(head + i) % items.size()]; }
  };
  Ring<can::CanFrame> waiting_;
  Ring<can::TimedFrame> echoes_;
  std::vector<can::CanFrame> on_bus_;
  std::size_t capacity_ = 256;  ///< at most the ring's
  bool abort_supported_ = true;
  std::uint64_t sent_ = 0;
  int aborts_ = 0;
  std::string uri_ = "fifo-test";
};

}  // namespace zenith::ctl::testing
