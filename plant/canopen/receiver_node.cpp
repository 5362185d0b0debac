#include "plant/canopen/receiver_node.hpp"

#include <cmath>
#include <stdexcept>

#include "can_frames/frames/pdo.hpp"

namespace zenith::plant::canopen {
namespace {

constexpr double kCentiPerUnit = 100.0;

/// value · 100 rounded to nearest (halves away from zero), saturated to [lo, hi]; NaN goes to
/// lo. Sets `saturated` when the value did not fit.
long to_centi(double value, long lo, long hi, bool& saturated) noexcept {
  const double centi = std::round(value * kCentiPerUnit);
  if (!(centi >= static_cast<double>(lo))) {
    saturated = true;
    return lo;
  }
  if (centi > static_cast<double>(hi)) {
    saturated = true;
    return hi;
  }
  return static_cast<long>(centi);
}

}  // namespace

ReceiverNode::ReceiverNode(const ReceiverConfig& config, ReceiverSource& source)
    : SlaveNode(slave_config_of(config, kReceiverDeviceType)), source_(source) {
  if (config.averaging_time_ms < kMinAveragingTimeMs ||
      config.averaging_time_ms > kMaxAveragingTimeMs) {
    throw std::invalid_argument("receiver: averaging time must be 1..1000 ms");
  }
  if (!transmission_type_supported(0x1800, config.transmission_type)) {
    throw std::invalid_argument("receiver: transmission type must be 1..240");
  }
  tpdo1_ =
      add_tpdo(1, config.transmission_type, 0, {0x21000010, 0x21010010, 0x21020008, 0x21030008});
  level_ = od().add(0x2100, 0, DataType::kInteger16, Access::kReadOnly, 0, "level (0.01 dBm)");
  cn0_ = od().add(0x2101, 0, DataType::kUnsigned16, Access::kReadOnly, 0, "C/N0 (0.01 dB-Hz)");
  status_ = od().add(0x2102, 0, DataType::kUnsigned8, Access::kReadOnly, 0,
                     "status: locked, level valid, interference");
  counter_ = od().add(0x2103, 0, DataType::kUnsigned8, Access::kReadOnly, 0, "measurement counter");
  averaging_time_ms_ =
      od().add(0x2110, 0, DataType::kUnsigned16, Access::kReadWrite, config.averaging_time_ms,
               {kMinAveragingTimeMs, kMaxAveragingTimeMs}, "averaging time (ms)");
  lock_threshold_ = od().add(0x2111, 0, DataType::kUnsigned16, Access::kReadWrite,
                             config.lock_threshold_centi_dbhz, "lock threshold (0.01 dB-Hz)");
}

std::uint16_t ReceiverNode::averaging_time_ms() const noexcept {
  return static_cast<std::uint16_t>(object_dictionary().get(averaging_time_ms_));
}

std::uint16_t ReceiverNode::lock_threshold_centi_dbhz() const noexcept {
  return static_cast<std::uint16_t>(object_dictionary().get(lock_threshold_));
}

can::ReceiverLevel ReceiverNode::measure(std::int64_t t_ns) noexcept {
  const ReceiverReading r = source_.reading_at(t_ns);
  bool saturated = false;
  can::ReceiverLevel m;
  m.node = node_id();
  m.level_centi_dbm = static_cast<std::int16_t>(to_centi(r.level_dbm, -32768, 32767, saturated));
  m.cn0_centi_dbhz = static_cast<std::uint16_t>(to_centi(r.cn0_dbhz, 0, 65535, saturated));
  m.locked = r.locked;
  m.level_valid = r.level_valid;
  m.interference = r.interference;
  if (saturated) ++saturated_readings_;
  return m;
}

void ReceiverNode::transmit(std::int64_t transmit_ns, FrameSink& out) noexcept {
  if (!operational() || !pdo_enabled(tpdo1_)) return;
  // A silenced PDO still measures: the counter shows the controller what it missed.
  can::ReceiverLevel m = measure(transmit_ns);
  m.counter = static_cast<std::uint8_t>(object_dictionary().get(counter_) + 1);
  od().set(level_, static_cast<std::uint16_t>(m.level_centi_dbm));
  od().set(cn0_, m.cn0_centi_dbhz);
  od().set(status_, can::receiver_status_bits(m));
  od().set(counter_, m.counter);
  emit_tpdo(tpdo1_, can::encode(m), transmit_ns, out);
}

void ReceiverNode::on_nmt_transition(can::NmtState, can::NmtState, std::int64_t,
                                     FrameSink&) noexcept {
  syncs_since_transmit_ = 0;  // every n-th SYNC counted from entering operational
}

void ReceiverNode::on_reset_communication(std::int64_t) noexcept { syncs_since_transmit_ = 0; }

void ReceiverNode::on_sync(const can::TimedFrame& sync, FrameSink& out) noexcept {
  if (sync_transmission_due(tpdo1_, syncs_since_transmit_)) transmit(sync.t_ns, out);
}

void ReceiverNode::after_write(const ObjectEntry& entry, std::int64_t now_ns,
                               FrameSink& out) noexcept {
  SlaveNode::after_write(entry, now_ns, out);
  if (entry.index == 0x1800) syncs_since_transmit_ = 0;
}

void ReceiverNode::before_read(ObjectEntry& entry, std::int64_t now_ns) noexcept {
  if (entry.index >= 0x2100 && entry.index <= 0x2102) {
    const can::ReceiverLevel m = measure(now_ns);
    if (entry.index == 0x2100) entry.value = static_cast<std::uint16_t>(m.level_centi_dbm);
    if (entry.index == 0x2101) entry.value = m.cn0_centi_dbhz;
    if (entry.index == 0x2102) entry.value = can::receiver_status_bits(m);
  }
  SlaveNode::before_read(entry, now_ns);
}

}  // namespace zenith::plant::canopen
