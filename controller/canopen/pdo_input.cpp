#include "controller/canopen/pdo_input.hpp"

#include "can_frames/frames/canopen_ids.hpp"
#include "can_frames/frames/pdo.hpp"

namespace zenith::ctl::canopen {
namespace {

constexpr std::uint16_t kIdTpdo3Base = 0x380;
constexpr std::uint16_t kIdTpdo4Base = 0x480;

}  // namespace

PdoInput::PdoInput(const NodeSlots& slots, EventLog& events,
                   std::uint32_t missing_limit_cycles) noexcept
    : slots_(slots), events_(events), missing_limit_(missing_limit_cycles) {}

void PdoInput::reset() noexcept {
  encoders_ = {};
  status_ = {};
  velocity_ = {};
  counters_ = {};
}

void PdoInput::stamp(SampleClock& clock, std::int64_t t_ns) noexcept {
  if (clock.count > 0 && t_ns < clock.t_ns) ++counters_.out_of_order;
  clock.t_ns = t_ns;
  ++clock.count;
  ++counters_.accepted;
}

PdoVerdict PdoInput::on_frame(const can::TimedFrame& timed) noexcept {
  const can::CanFrame& f = timed.frame;
  const std::uint16_t fc = can::function_code_of(f.id);
  if (fc != can::kIdTpdo1Base && fc != can::kIdTpdo2Base && fc != kIdTpdo3Base &&
      fc != kIdTpdo4Base) {
    return PdoVerdict::kNotPdo;
  }
  if ((f.flags & (can::kFlagRtr | can::kFlagExtended | can::kFlagError)) != 0) {
    ++counters_.remote;
    return PdoVerdict::kRemote;
  }
  const int slot = slots_.slot_of(can::node_of(f.id));
  if (slot < 0) {
    ++counters_.unknown_node;
    return PdoVerdict::kUnknownNode;
  }
  const NodeSlot& node = slots_[slot];
  const auto leg = static_cast<unsigned>(node.leg_index);
  if (node.kind == NodeKind::kEncoder && fc == can::kIdTpdo1Base) {
    can::EncoderPosition p;
    if (!can::decode(f, p).ok()) {
      ++counters_.wrong_length;  // the only check left after id and flags
      return PdoVerdict::kWrongLength;
    }
    encoders_[leg].position_counts = p.position_counts;
    stamp(encoders_[leg].clock, timed.t_ns);
    return PdoVerdict::kAccepted;
  }
  if (node.kind == NodeKind::kDrive && fc == can::kIdTpdo1Base) {
    can::DriveStatus s;
    if (!can::decode(f, s).ok()) {
      ++counters_.wrong_length;
      return PdoVerdict::kWrongLength;
    }
    status_[leg].statusword = s.statusword;
    status_[leg].position_actual_pu = s.position_actual_pu;
    stamp(status_[leg].clock, timed.t_ns);
    return PdoVerdict::kAccepted;
  }
  if (node.kind == NodeKind::kDrive && fc == can::kIdTpdo2Base) {
    can::DriveVelocity v;
    if (!can::decode(f, v).ok()) {
      ++counters_.wrong_length;
      return PdoVerdict::kWrongLength;
    }
    velocity_[leg].velocity_actual_pu_s = v.velocity_actual_pu_s;
    velocity_[leg].following_error_pu = v.following_error_pu;
    stamp(velocity_[leg].clock, timed.t_ns);
    return PdoVerdict::kAccepted;
  }
  ++counters_.unmapped;
  return PdoVerdict::kUnmapped;
}

void PdoInput::close(SampleClock& c, std::uint8_t node, std::int64_t now_ns, bool expect) noexcept {
  c.in_last_cycle = static_cast<std::uint32_t>(c.count - c.count_at_cycle);
  c.count_at_cycle = c.count;
  if (c.in_last_cycle > 0) {
    if (c.missing_reported) {
      events_.push(EventKind::kPdoResumed, node, now_ns, c.missing_cycles);
      c.missing_reported = false;
    }
    c.missing_cycles = 0;
    return;
  }
  ++c.missing_cycles;
  if (expect && !c.missing_reported && missing_limit_ > 0 && c.missing_cycles >= missing_limit_) {
    c.missing_reported = true;
    events_.push(EventKind::kPdoMissing, node, now_ns, c.missing_cycles);
  }
}

void PdoInput::end_cycle(std::int64_t now_ns, bool expect_samples) noexcept {
  for (int leg = 0; leg < can::kLegCount; ++leg) {
    const auto i = static_cast<unsigned>(leg);
    close(encoders_[i].clock, slots_[encoder_slot(leg)].node_id, now_ns, expect_samples);
    close(status_[i].clock, slots_[drive_slot(leg)].node_id, now_ns, expect_samples);
    close(velocity_[i].clock, slots_[drive_slot(leg)].node_id, now_ns, expect_samples);
  }
}

}  // namespace zenith::ctl::canopen
