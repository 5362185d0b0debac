#include "plant/canopen/slave_node.hpp"

#include <algorithm>
#include <stdexcept>

#include "can_frames/frames/canopen_ids.hpp"
#include "can_frames/frames/emcy.hpp"
#include "can_frames/frames/nmt.hpp"

namespace zenith::plant::canopen {
namespace {

constexpr std::uint16_t kRpdoCommBase = 0x1400;
constexpr std::uint16_t kRpdoMapBase = 0x1600;
constexpr std::uint16_t kTpdoCommBase = 0x1800;
constexpr std::uint16_t kTpdoMapBase = 0x1A00;
constexpr std::uint32_t kSyncCobId = can::kIdSync;
/// COB-ID bits that identify the frame: the 29 id bits and bit 29 (extended format).
constexpr std::uint32_t kCobIdFrameBits = 0x3FFFFFFFu & ~kCobIdNoRtr;
/// Guards advance() against a profile that does not move its deadline on.
constexpr int kMaxEventsPerCall = 1 << 20;

bool is_pdo_comm_index(std::uint16_t index) noexcept {
  return (index >= kRpdoCommBase && index < kRpdoMapBase) ||
         (index >= kTpdoCommBase && index < kTpdoMapBase);
}

std::uint32_t code(can::SdoAbortCode c) noexcept { return static_cast<std::uint32_t>(c); }

}  // namespace

SlaveNode::SlaveNode(const SlaveConfig& config)
    : node_id_(config.node_id), clock_(config.clock_drift_ppm) {
  if (!can::is_node_id(config.node_id)) throw std::invalid_argument("node id must be 1..127");
  od_.add(0x1000, 0, DataType::kUnsigned32, Access::kConst, config.device_type, "device type");
  error_register_ =
      od_.add(0x1001, 0, DataType::kUnsigned8, Access::kReadOnly, 0, "error register");
  od_.add(0x1005, 0, DataType::kUnsigned32, Access::kReadWrite, kSyncCobId, "COB-ID SYNC");
  od_.add(0x1014, 0, DataType::kUnsigned32, Access::kReadOnly, can::kIdEmcyBase + node_id_,
          "COB-ID EMCY");
  heartbeat_ms_ = od_.add(0x1017, 0, DataType::kUnsigned16, Access::kReadWrite, config.heartbeat_ms,
                          "producer heartbeat time (ms)");
  od_.add(0x1018, 0, DataType::kUnsigned8, Access::kConst, 4, "identity: highest sub-index");
  od_.add(0x1018, 1, DataType::kUnsigned32, Access::kReadOnly, config.identity.vendor_id,
          "vendor-ID");
  od_.add(0x1018, 2, DataType::kUnsigned32, Access::kReadOnly, config.identity.product_code,
          "product code");
  od_.add(0x1018, 3, DataType::kUnsigned32, Access::kReadOnly, config.identity.revision_number,
          "revision number");
  od_.add(0x1018, 4, DataType::kUnsigned32, Access::kReadOnly, config.identity.serial_number,
          "serial number");
}

PdoParameters SlaveNode::add_tpdo(int number, std::uint8_t transmission_type,
                                  std::uint16_t event_timer_ms,
                                  std::initializer_list<std::uint32_t> mapping) {
  const auto offset = static_cast<std::uint16_t>(number - 1);
  const std::uint32_t cob_id =
      kCobIdNoRtr | (can::kIdTpdo1Base + 0x100u * offset + static_cast<std::uint32_t>(node_id_));
  return add_pdo(static_cast<std::uint16_t>(kTpdoCommBase + offset), cob_id, transmission_type,
                 event_timer_ms, true, mapping);
}

PdoParameters SlaveNode::add_rpdo(int number, std::uint8_t transmission_type,
                                  std::uint16_t event_timer_ms,
                                  std::initializer_list<std::uint32_t> mapping) {
  const auto offset = static_cast<std::uint16_t>(number - 1);
  const std::uint32_t cob_id =
      can::kIdRpdo1Base + 0x100u * offset + static_cast<std::uint32_t>(node_id_);
  return add_pdo(static_cast<std::uint16_t>(kRpdoCommBase + offset), cob_id, transmission_type,
                 event_timer_ms, false, mapping);
}

PdoParameters SlaveNode::add_pdo(std::uint16_t comm_index, std::uint32_t cob_id,
                                 std::uint8_t transmission_type, std::uint16_t event_timer_ms,
                                 bool has_inhibit, std::initializer_list<std::uint32_t> mapping) {
  PdoParameters p;
  od_.add(comm_index, 0, DataType::kUnsigned8, Access::kConst, 5,
          "communication: highest sub-index");
  p.cob_id = od_.add(comm_index, 1, DataType::kUnsigned32, Access::kReadWrite, cob_id, "COB-ID");
  p.transmission_type = od_.add(comm_index, 2, DataType::kUnsigned8, Access::kReadWrite,
                                transmission_type, "transmission type");
  if (has_inhibit) {
    od_.add(comm_index, 3, DataType::kUnsigned16, Access::kReadWrite, 0,
            "inhibit time (100 us, stored, not applied)");
  }
  // On an RPDO the event timer is the deadline monitor: the RPDO timeout.
  p.event_timer_ms =
      od_.add(comm_index, 5, DataType::kUnsigned16, Access::kReadWrite, event_timer_ms,
              has_inhibit ? "event timer (ms)" : "event timer: RPDO timeout (ms, 0 off)");
  const auto map_index = static_cast<std::uint16_t>(comm_index + 0x200);
  od_.add(map_index, 0, DataType::kUnsigned8, Access::kReadOnly,
          static_cast<std::uint32_t>(mapping.size()), "mapping: number of objects");
  std::uint8_t sub = 1;
  for (std::uint32_t m : mapping) {
    od_.add(map_index, sub++, DataType::kUnsigned32, Access::kReadOnly, m, "mapped object");
  }
  return p;
}

void SlaveNode::on_frame(const can::TimedFrame& frame, FrameSink& out) noexcept {
  if (!powered_) return;
  run_due(frame.t_ns, false, out);
  const can::CanFrame& f = frame.frame;
  if (!can::is_valid(f) ||
      (f.flags & (can::kFlagRtr | can::kFlagExtended | can::kFlagError)) != 0) {
    return;
  }
  if (f.id == can::kIdNmt) {
    handle_nmt(frame, out);
  } else if (f.id == can::kIdSync) {
    // CiA 301 processes SYNC in pre-operational and operational only.
    if (f.len <= 1 && state_ != can::NmtState::kStopped) on_sync(frame, out);
  } else if (f.id == static_cast<std::uint32_t>(can::kIdSdoClientToServerBase + node_id_)) {
    if (state_ != can::NmtState::kStopped) serve_sdo_request(frame, node_id_, od_, *this, out);
  } else {
    on_other_frame(frame, out);
  }
}

void SlaveNode::advance(std::int64_t now_ns, FrameSink& out) noexcept {
  if (powered_) run_due(now_ns, true, out);
}

std::int64_t SlaveNode::next_deadline_ns() const noexcept {
  if (!powered_) return kNever;
  return std::min(heartbeat_timer_.next_ns(), next_profile_deadline_ns());
}

void SlaveNode::run_due(std::int64_t limit_ns, bool inclusive, FrameSink& out) noexcept {
  for (int i = 0; i < kMaxEventsPerCall; ++i) {
    const std::int64_t heartbeat_ns = heartbeat_timer_.next_ns();
    const std::int64_t profile_ns = next_profile_deadline_ns();
    const std::int64_t next = std::min(heartbeat_ns, profile_ns);
    if (next == kNever || next > limit_ns || (!inclusive && next == limit_ns)) return;
    if (heartbeat_ns <= profile_ns) {
      if (!heartbeat_stopped_) out.emit_at(can::encode(can::Heartbeat{node_id_, state_}), next);
      heartbeat_timer_.step();
    } else {
      run_profile_deadline(next, out);
    }
  }
}

void SlaveNode::power_on(std::int64_t now_ns, FrameSink& out) noexcept {
  powered_ = true;
  state_ = can::NmtState::kBootUp;
  reset(true, now_ns, out);
}

void SlaveNode::power_off() noexcept {
  powered_ = false;
  state_ = can::NmtState::kBootUp;
  heartbeat_timer_.stop();
  on_power_off();
}

void SlaveNode::handle_nmt(const can::TimedFrame& frame, FrameSink& out) noexcept {
  can::NmtFrame nmt;
  if (!can::decode(frame.frame, nmt).ok()) return;
  if (nmt.node != 0 && nmt.node != node_id_) return;
  switch (nmt.command) {
    case can::NmtCommand::kStart:
      enter(can::NmtState::kOperational, frame.t_ns, out);
      break;
    case can::NmtCommand::kStop:
      enter(can::NmtState::kStopped, frame.t_ns, out);
      break;
    case can::NmtCommand::kEnterPreOperational:
      enter(can::NmtState::kPreOperational, frame.t_ns, out);
      break;
    case can::NmtCommand::kResetNode:
      reset(true, frame.t_ns, out);
      break;
    case can::NmtCommand::kResetCommunication:
      reset(false, frame.t_ns, out);
      break;
  }
}

void SlaveNode::enter(can::NmtState to, std::int64_t now_ns, FrameSink& out) noexcept {
  if (to == state_) return;
  const can::NmtState from = state_;
  state_ = to;
  on_nmt_transition(from, to, now_ns, out);
}

void SlaveNode::reset(bool application, std::int64_t now_ns, FrameSink& out) noexcept {
  const can::NmtState from = state_;
  if (application) {
    od_.restore_power_on(0x2000, 0xFFFF);
    errors_.clear_all();
    on_reset_application(now_ns);
  }
  od_.restore_power_on(0x1000, 0x1FFF);
  od_.set(error_register_, errors_.error_register());
  on_reset_communication(now_ns);
  state_ = can::NmtState::kPreOperational;
  restart_heartbeat(now_ns);
  out.emit_at(can::encode(can::Heartbeat{node_id_, can::NmtState::kBootUp}), now_ns);
  if (from != can::NmtState::kBootUp && from != state_) {
    on_nmt_transition(from, state_, now_ns, out);
  }
}

void SlaveNode::restart_heartbeat(std::int64_t now_ns) noexcept {
  heartbeat_timer_.start(now_ns, static_cast<std::int64_t>(od_.get(heartbeat_ms_)) * kNsPerMs,
                         clock_);
}

void SlaveNode::emit_tpdo(const PdoParameters& pdo, const can::CanFrame& frame, std::int64_t due_ns,
                          FrameSink& out) noexcept {
  if (!operational() || pdo_silent_ || !pdo_enabled(pdo)) return;
  out.emit_at(frame, due_ns);
}

bool SlaveNode::sync_transmission_due(const PdoParameters& pdo,
                                      unsigned& syncs_since_transmit) const noexcept {
  const std::uint32_t type = od_.get(pdo.transmission_type);
  if (!operational() || type < 1 || type > 240) return false;
  if (++syncs_since_transmit < type) return false;
  syncs_since_transmit = 0;
  return true;
}

void SlaveNode::raise_error(std::uint16_t error_code, std::int64_t now_ns, FrameSink& out,
                            const std::array<std::uint8_t, 5>& manufacturer_data) noexcept {
  if (!powered_ || !errors_.raise(error_code)) return;
  od_.set(error_register_, errors_.error_register());
  emit_emcy(error_code, manufacturer_data, now_ns, out);
}

void SlaveNode::clear_error(std::uint16_t error_code, std::int64_t now_ns,
                            FrameSink& out) noexcept {
  if (!powered_ || !errors_.clear(error_code)) return;
  od_.set(error_register_, errors_.error_register());
  if (errors_.active_count() == 0) emit_emcy(can::kEmcyErrorReset, {}, now_ns, out);
}

void SlaveNode::clear_all_errors(std::int64_t now_ns, FrameSink& out) noexcept {
  if (errors_.active_count() == 0) return;
  errors_.clear_all();
  od_.set(error_register_, 0);
  emit_emcy(can::kEmcyErrorReset, {}, now_ns, out);
}

void SlaveNode::emit_emcy(std::uint16_t error_code,
                          const std::array<std::uint8_t, 5>& manufacturer_data, std::int64_t now_ns,
                          FrameSink& out) noexcept {
  // CiA 301: no EMCY in stopped.
  if (state_ != can::NmtState::kPreOperational && state_ != can::NmtState::kOperational) return;
  can::Emergency emcy;
  emcy.node = node_id_;
  emcy.error_code = error_code;
  emcy.error_register = errors_.error_register();
  emcy.manufacturer_data = manufacturer_data;
  out.emit_at(can::encode(emcy), now_ns);
}

std::uint32_t SlaveNode::check_write(const ObjectEntry& entry, std::uint32_t value) noexcept {
  if (entry.index == 0x1005) {
    // SYNC consumer on 0x080 only: the SYNC id is fixed in Zenith (DESIGN.md §5).
    return value == kSyncCobId ? kSdoAccept : code(can::SdoAbortCode::kInvalidValue);
  }
  if (is_pdo_comm_index(entry.index) && entry.subindex == 1) {
    // Only bit 31 (valid) may change: the identifiers are fixed, RTR is never served.
    const bool same_frame = (value & kCobIdFrameBits) == (entry.power_on_value & kCobIdFrameBits);
    return same_frame ? kSdoAccept : code(can::SdoAbortCode::kInvalidValue);
  }
  if (is_pdo_comm_index(entry.index) && entry.subindex == 2) {
    return transmission_type_supported(entry.index, static_cast<std::uint8_t>(value))
               ? kSdoAccept
               : code(can::SdoAbortCode::kInvalidValue);
  }
  return kSdoAccept;
}

void SlaveNode::after_write(const ObjectEntry& entry, std::int64_t now_ns, FrameSink&) noexcept {
  if (entry.index == 0x1017) {
    restart_heartbeat(now_ns);  // a new producer time takes effect at once
  } else if (is_pdo_comm_index(entry.index) && entry.subindex == 1) {
    const EntryHandle h = od_.handle_of(entry.index, 1);
    od_.set(h, (entry.value & ~kCobIdNoRtr) | (entry.power_on_value & kCobIdNoRtr));
  }
}

void SlaveNode::before_read(ObjectEntry&, std::int64_t) noexcept {}

bool SlaveNode::transmission_type_supported(std::uint16_t, std::uint8_t type) const noexcept {
  return type >= 1 && type <= 240;
}

void SlaveNode::on_nmt_transition(can::NmtState, can::NmtState, std::int64_t, FrameSink&) noexcept {
}
void SlaveNode::on_reset_application(std::int64_t) noexcept {}
void SlaveNode::on_reset_communication(std::int64_t) noexcept {}
void SlaveNode::on_power_off() noexcept {}
void SlaveNode::on_sync(const can::TimedFrame&, FrameSink&) noexcept {}
void SlaveNode::on_other_frame(const can::TimedFrame&, FrameSink&) noexcept {}
std::int64_t SlaveNode::next_profile_deadline_ns() const noexcept { return kNever; }
void SlaveNode::run_profile_deadline(std::int64_t, FrameSink&) noexcept {}

}  // namespace zenith::plant::canopen
