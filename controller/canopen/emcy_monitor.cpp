#include "controller/canopen/emcy_monitor.hpp"

namespace zenith::ctl::canopen {

EmcyMonitor::EmcyMonitor(const NodeSlots& slots, EventLog& events) noexcept
    : slots_(slots), events_(events) {}

void EmcyMonitor::on_emcy(int slot, const can::Emergency& emcy, std::int64_t t_ns) noexcept {
  EmcyStatus& s = status_[static_cast<unsigned>(slot)];
  s.error_code = emcy.error_code;
  s.error_register = emcy.error_register;
  s.manufacturer_data = emcy.manufacturer_data;
  s.t_ns = t_ns;
  const std::uint8_t node = slots_[slot].node_id;
  if (emcy.error_code == can::kEmcyErrorReset) {
    s.error_active = false;
    ++s.resets;
    events_.push(EventKind::kEmcyReset, node, t_ns, 0, emcy.error_register);
    return;
  }
  s.error_active = true;
  s.last_error = emcy.error_code;
  ++s.errors;
  events_.push(EventKind::kEmcyError, node, t_ns, emcy.error_code, emcy.error_register);
}

}  // namespace zenith::ctl::canopen
