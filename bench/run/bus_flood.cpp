#include "bench/run/bus_flood.hpp"

#include <algorithm>

#include "can_frames/bus/real_time_clock.hpp"
#include "can_frames/sim/frame_timing.hpp"

namespace zenith::bench {

FloodTopUp::FloodTopUp(double fraction, std::uint32_t id, std::int64_t bitrate_bps)
    : fraction_(fraction), bitrate_bps_(bitrate_bps) {
  frame_.id = id;
  frame_.len = 8;
  frame_bits_ = can::sim::frame_bits(frame_);
}

int FloodTopUp::due(std::int64_t elapsed_ns, std::int64_t bus_bits) const {
  const double wanted_bits =
      fraction_ * static_cast<double>(bitrate_bps_) * static_cast<double>(elapsed_ns) * 1e-9;
  const double deficit = wanted_bits - static_cast<double>(bus_bits);
  return std::clamp(static_cast<int>(deficit / frame_bits_), 0, kMaxBurst);
}

const can::CanFrame& FloodTopUp::next() {
  frame_.data[0] = counter_++;
  return frame_;
}

BusFlood::BusFlood(const std::string& uri, double fraction, std::uint32_t id,
                   std::int64_t bitrate_bps, const std::atomic<std::int64_t>& bus_bits)
    : fraction_(fraction), id_(id), bitrate_bps_(bitrate_bps), bus_bits_(bus_bits) {
  can::BusOptions o;
  o.client_name = "flood";
  bus_ = can::open_bus(uri, o);
  thread_ = std::thread([this] { run(); });
}

BusFlood::~BusFlood() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void BusFlood::run() {
  can::RealTimeClock clock;
  FloodTopUp flood(fraction_, id_, bitrate_bps_);
  const std::int64_t t0 = clock.now_ns();
  const std::int64_t bits0 = bus_bits_.load();
  for (std::int64_t next = t0 + FloodTopUp::kStepNs; !stop_.load(); next += FloodTopUp::kStepNs) {
    clock.sleep_until(next);
    const int n = flood.due(clock.now_ns() - t0, bus_bits_.load() - bits0);
    for (int i = 0; i < n; ++i) {
      if (bus_->send(flood.next()) == can::BusStatus::kOk) {
        sent_.fetch_add(1);
      } else {
        refused_.fetch_add(1);
      }
    }
  }
}

}  // namespace zenith::bench
