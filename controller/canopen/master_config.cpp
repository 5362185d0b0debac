#include "controller/canopen/master_config.hpp"

#include "controller/canopen/pdo_output.hpp"

namespace zenith::ctl::canopen {

std::string validate(const MasterConfig& c) {
  if (std::string e = can::validate(c.can); !e.empty()) return "can." + e;
  if (c.receiver.lost_timeout_ns <= 0) return "receiver.lost_timeout_ns: must be > 0";
  const StartupConfig& s = c.startup;
  if (s.sdo.response_timeout_ns <= 0) return "startup.sdo.response_timeout_ns: must be > 0";
  if (s.sdo.retries < 0 || s.sdo.retries > 10) return "startup.sdo.retries: must be 0..10";
  if (s.boot_timeout_ns <= 0) return "startup.boot_timeout_ns: must be > 0";
  if (s.operational_timeout_ns <= 0) return "startup.operational_timeout_ns: must be > 0";
  if (s.max_boot_ups_per_node < 1) return "startup.max_boot_ups_per_node: must be >= 1";
  if (s.heartbeat_producer_ms == 0) {
    return "startup.heartbeat_producer_ms: must be > 0 (the master consumes every heartbeat)";
  }
  if (s.heartbeat_timeout_factor < 2) {
    return "startup.heartbeat_timeout_factor: must be >= 2 (one late heartbeat is not a loss)";
  }
  if (s.encoder_cyclic_timer_ms == 0) return "startup.encoder_cyclic_timer_ms: must be > 0";
  if (s.encoder_transmission_type == 0) {
    return "startup.encoder_transmission_type: must be 1..255";  // 0 (acyclic) sends nothing here
  }
  if (s.rpdo_timeout_ms == 0) {
    return "startup.rpdo_timeout_ms: must be > 0 (a drive must stop when the master dies)";
  }
  if (s.mode_display_reads == 0) return "startup.mode_display_reads: must be >= 1";
  if (!SyncProducer::valid_overflow(c.cycle.sync_counter_overflow)) {
    return "cycle.sync_counter_overflow: must be 0 or 2..240";
  }
  if (c.drive.state_timeout_ns <= 0) return "drive.state_timeout_ns: must be > 0";
  if (c.drive.quick_stop_wait_ns < 0) return "drive.quick_stop_wait_ns: must be >= 0";
  if (c.drive.disable_timeout_ns <= 0) return "drive.disable_timeout_ns: must be > 0";
  if (c.drive.fault_reset_attempts < 1) return "drive.fault_reset_attempts: must be >= 1";
  if (c.shutdown.standstill_velocity_pu_s < 0) {
    return "shutdown.standstill_velocity_pu_s: must be >= 0";
  }
  if (c.shutdown.standstill_timeout_ns < 0) return "shutdown.standstill_timeout_ns: must be >= 0";
  if (c.shutdown.disable_timeout_ns <= 0) return "shutdown.disable_timeout_ns: must be > 0";
  return {};
}

}  // namespace zenith::ctl::canopen
