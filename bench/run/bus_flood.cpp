#include "bench/run/bus_flood.hpp"

#include <algorithm>

#include "can_frames/bus/real_time_clock.hpp"
#include "can_frames/sim/frame_timing.hpp"

namespace zenith::bench {
namespace {

constexpr std::int64_t kStepNs = 1'000'000;
// Frames per step at most: a burst after a stall would otherwise monopolise the bus.
constexpr int kMaxBurst = 12;

}  // namespace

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
  can::CanFrame frame{};
  frame.id = id_;
  frame.len = 8;
  const int bits = can::sim::frame_bits(frame);
  const std::int64_t t0 = clock.now_ns();
  const std::int64_t bits0 = bus_bits_.load();
  std::uint8_t counter = 0;
  for (std::int64_t next = t0 + kStepNs; !stop_.load(); next += kStepNs) {
    clock.sleep_until(next);
    const double elapsed_s = static_cast<double>(clock.now_ns() - t0) * 1e-9;
    const double wanted_bits = fraction_ * static_cast<double>(bitrate_bps_) * elapsed_s;
    const double deficit = wanted_bits - static_cast<double>(bus_bits_.load() - bits0);
    const int n = std::clamp(static_cast<int>(deficit / bits), 0, kMaxBurst);
    for (int i = 0; i < n; ++i) {
      frame.data[0] = counter++;
      if (bus_->send(frame) == can::BusStatus::kOk) {
        sent_.fetch_add(1);
      } else {
        refused_.fetch_add(1);
      }
    }
  }
}

}  // namespace zenith::bench
