// A low-priority flooding node: keeps the total bus load at a fraction of the
// bitrate by sending frames of a high (low-priority) identifier from its own bus connection,
// topping up every millisecond to what the recorder has counted so far. FloodTopUp is its
// arithmetic, whatever the clock: BusFlood steps it in real time on a thread of its own; a
// participant of the built-in bus can step it in virtual time.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "can_frames/bus/bus.hpp"

namespace zenith::bench {

/// Every kStepNs the flood tops the bus up to `fraction` of `bitrate_bps` (every frame on the
/// bus counted since it began, its own included) with 8-byte frames of `id`, at most kMaxBurst
/// at once: a burst after a stall would otherwise monopolise the bus.
class FloodTopUp {
 public:
  static constexpr std::int64_t kStepNs = 1'000'000;
  static constexpr int kMaxBurst = 12;

  FloodTopUp(double fraction, std::uint32_t id, std::int64_t bitrate_bps);
  /// How many frames to send `elapsed_ns` after the flood began, `bus_bits` counted since.
  int due(std::int64_t elapsed_ns, std::int64_t bus_bits) const;
  /// The next frame to send (its first byte counts the frames).
  const can::CanFrame& next();
  /// The bits one flood frame takes on the bus.
  int frame_bits() const { return frame_bits_; }

 private:
  double fraction_;
  std::int64_t bitrate_bps_;
  can::CanFrame frame_{};
  int frame_bits_;
  std::uint8_t counter_ = 0;
};

class BusFlood {
 public:
  /// `bus_bits`: the bits of every frame on the bus so far (the recorder's count, own frames
  /// included). Throws can::BusError when the bus cannot be opened.
  BusFlood(const std::string& bus_uri, double fraction, std::uint32_t id, std::int64_t bitrate_bps,
           const std::atomic<std::int64_t>& bus_bits);
  ~BusFlood();
  BusFlood(const BusFlood&) = delete;
  BusFlood& operator=(const BusFlood&) = delete;

  std::uint64_t sent() const { return sent_.load(); }
  std::uint64_t refused() const { return refused_.load(); }  ///< the bus queue was full

 private:
  void run();

  std::unique_ptr<can::Bus> bus_;
  double fraction_;
  std::uint32_t id_;
  std::int64_t bitrate_bps_;
  const std::atomic<std::int64_t>& bus_bits_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> sent_{0}, refused_{0};
  std::thread thread_;
};

}  // namespace zenith::bench
