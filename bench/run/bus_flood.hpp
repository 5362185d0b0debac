// A low-priority flooding node: keeps the total bus load at a fraction of the
// bitrate by sending frames of a high (low-priority) identifier from its own bus connection,
// topping up every millisecond to what the recorder has counted so far.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "can_frames/bus/bus.hpp"

namespace zenith::bench {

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
