#include "plant/canopen/encoder_node.hpp"

#include <stdexcept>

#include "can_frames/frames/pdo.hpp"

namespace zenith::plant::canopen {
namespace {

bool is_cyclic_type(std::uint32_t type) noexcept { return type == 254 || type == 255; }

}  // namespace

EncoderNode::EncoderNode(const EncoderConfig& config, EncoderSource& source)
    : SlaveNode(slave_config_of(config, kEncoderDeviceType)),
      source_(source),
      physical_counts_per_rev_(config.physical_counts_per_rev) {
  if (config.physical_counts_per_rev == 0 || config.counts_per_rev == 0 ||
      config.counts_per_rev > config.physical_counts_per_rev) {
    throw std::invalid_argument("encoder: counts_per_rev must be 1 .. physical_counts_per_rev");
  }
  if (!transmission_type_supported(0x1800, config.transmission_type)) {
    throw std::invalid_argument("encoder: transmission type must be 1..240, 254 or 255");
  }
  tpdo1_ = add_tpdo(1, config.transmission_type, config.cyclic_timer_ms, {0x60040020});
  const ObjectDictionary::Range resolution{1, config.physical_counts_per_rev};
  units_per_rev_ = od().add(0x6001, 0, DataType::kUnsigned32, Access::kReadWrite,
                            config.counts_per_rev, resolution, "measuring units per revolution");
  total_range_ = od().add(0x6002, 0, DataType::kUnsigned32, Access::kReadWrite,
                          config.counts_per_rev, resolution, "total measuring range");
  position_ = od().add(0x6004, 0, DataType::kUnsigned32, Access::kReadOnly, 0, "position value");
  cyclic_timer_ms_ = od().add(0x6200, 0, DataType::kUnsigned16, Access::kReadWrite,
                              config.cyclic_timer_ms, "cyclic timer (ms)");
  od().add(0x6501, 0, DataType::kUnsigned32, Access::kConst, config.physical_counts_per_rev,
           "single-turn resolution");
}

std::uint32_t EncoderNode::measuring_units_per_rev() const noexcept {
  return object_dictionary().entry(units_per_rev_).value;
}

std::uint32_t EncoderNode::total_measuring_range() const noexcept {
  return object_dictionary().entry(total_range_).value;
}

std::uint32_t EncoderNode::scale(std::uint32_t physical_counts) const noexcept {
  const std::uint64_t phys = physical_counts % physical_counts_per_rev_;
  const std::uint64_t units = phys * measuring_units_per_rev() / physical_counts_per_rev_;
  return static_cast<std::uint32_t>(units % total_measuring_range());
}

bool EncoderNode::cyclic() const noexcept {
  return is_cyclic_type(object_dictionary().get(tpdo1_.transmission_type));
}

void EncoderNode::restart_transmission(std::int64_t now_ns) noexcept {
  syncs_since_transmit_ = 0;
  const std::uint32_t period_ms = object_dictionary().get(cyclic_timer_ms_);
  if (operational() && cyclic() && period_ms > 0) {
    cyclic_timer_.start(now_ns, static_cast<std::int64_t>(period_ms) * kNsPerMs, local_clock());
  } else {
    cyclic_timer_.stop();
  }
}

void EncoderNode::transmit(std::int64_t transmit_ns, FrameSink& out) noexcept {
  if (!operational() || pdo_silent() || !pdo_enabled(tpdo1_)) return;
  const std::uint32_t value = scale(source_.position_counts(transmit_ns));
  od().set(position_, value);
  emit_tpdo(tpdo1_, can::encode(can::EncoderPosition{node_id(), value}), transmit_ns, out);
}

void EncoderNode::on_nmt_transition(can::NmtState, can::NmtState, std::int64_t now_ns,
                                    FrameSink&) noexcept {
  restart_transmission(now_ns);  // the cyclic timer starts on entering operational
}

void EncoderNode::on_reset_application(std::int64_t) noexcept { cyclic_timer_.stop(); }
void EncoderNode::on_reset_communication(std::int64_t) noexcept {
  cyclic_timer_.stop();
  syncs_since_transmit_ = 0;
}
void EncoderNode::on_power_off() noexcept { cyclic_timer_.stop(); }

void EncoderNode::on_sync(const can::TimedFrame& sync, FrameSink& out) noexcept {
  if (sync_transmission_due(tpdo1_, syncs_since_transmit_)) transmit(sync.t_ns, out);
}

std::int64_t EncoderNode::next_profile_deadline_ns() const noexcept {
  return cyclic_timer_.next_ns();
}

void EncoderNode::run_profile_deadline(std::int64_t due_ns, FrameSink& out) noexcept {
  transmit(due_ns, out);
  cyclic_timer_.step();
}

std::uint32_t EncoderNode::check_write(const ObjectEntry& entry, std::uint32_t value) noexcept {
  if (entry.index == 0x6002 && value > measuring_units_per_rev()) {
    return static_cast<std::uint32_t>(can::SdoAbortCode::kValueTooHigh);  // single-turn
  }
  return SlaveNode::check_write(entry, value);
}

void EncoderNode::after_write(const ObjectEntry& entry, std::int64_t now_ns,
                              FrameSink& out) noexcept {
  SlaveNode::after_write(entry, now_ns, out);
  if (entry.index == 0x6001) {
    od().set(total_range_, entry.value);  // single-turn: the range follows the resolution
  } else if (entry.index == 0x6200) {
    od().set(tpdo1_.event_timer_ms, entry.value);  // CiA 406: 0x6200 is TPDO1's event timer
    restart_transmission(now_ns);
  } else if (entry.index == 0x1800) {
    if (entry.subindex == 5) od().set(cyclic_timer_ms_, entry.value);
    restart_transmission(now_ns);
  }
}

void EncoderNode::before_read(ObjectEntry& entry, std::int64_t now_ns) noexcept {
  if (entry.index == 0x6004) entry.value = scale(source_.position_counts(now_ns));
  SlaveNode::before_read(entry, now_ns);
}

bool EncoderNode::transmission_type_supported(std::uint16_t, std::uint8_t type) const noexcept {
  return (type >= 1 && type <= 240) || is_cyclic_type(type);
}

}  // namespace zenith::plant::canopen
