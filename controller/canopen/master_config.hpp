// Everything the CANopen master is told: the installation (node map, encoder resolutions, drive
// scaling), the values it configures into the nodes, and its timeouts. Defaults are Zenith's
// plant; times are bus-clock nanoseconds unless the name says _ms (a value written to a node).
#pragma once

#include <cstdint>
#include <string>

#include "can_frames/frames/can_config.hpp"
#include "controller/canopen/drive_commander.hpp"
#include "controller/canopen/receiver_link.hpp"
#include "controller/canopen/sdo_client.hpp"

namespace zenith::ctl::canopen {

struct StartupConfig {
  SdoTiming sdo{};  ///< 200 ms per attempt, 2 retries
  /// After NMT reset communication (or for a node still powering up): the boot-up must come.
  std::int64_t boot_timeout_ns = 2000 * kNsPerMs;
  /// After NMT start: a heartbeat saying operational must come from every node.
  std::int64_t operational_timeout_ns = 1000 * kNsPerMs;
  /// Boot-ups of one node during start-up before it is declared unstable.
  int max_boot_ups_per_node = 3;

  std::uint16_t heartbeat_producer_ms = 100;       ///< 0x1017 on every node
  std::uint32_t heartbeat_timeout_factor = 3;      ///< consumer timeout = factor x producer time
  std::uint16_t encoder_cyclic_timer_ms = 10;      ///< 0x6200
  std::uint8_t encoder_transmission_type = 254;    ///< 0x1800:02 (254: on the encoder's timer)
  std::uint32_t following_error_window_pu = 8192;  ///< 0x6065
  std::uint16_t following_error_timeout_ms = 50;   ///< 0x6066
  std::uint16_t rpdo_timeout_ms = 100;             ///< 0x1400:05: the drive quick-stops after it
  /// 0x6061 must show CSP after 0x6060 = 8; read this many times, this far apart.
  std::uint8_t mode_display_reads = 5;
  std::int64_t mode_display_reread_ns = 10 * kNsPerMs;

  std::int64_t heartbeat_timeout_ns() const noexcept {
    return static_cast<std::int64_t>(heartbeat_producer_ms) * heartbeat_timeout_factor * kNsPerMs;
  }
};

struct CycleConfig {
  /// The master sends SYNC each cycle (real time). False in lockstep, where the plant does.
  bool produce_sync = true;
  /// cycle() sends the drives' RPDOs just before its SYNC. False: the caller sends them itself
  /// with send_drive_rpdos() once its targets are computed (after the SYNC's TPDOs arrived), so
  /// they reach the drives well before the next SYNC and their latency after SYNC is visible.
  bool rpdos_in_cycle = true;
  std::uint8_t sync_counter_overflow = 240;    ///< 0: SYNC without counter; 2..240
  std::uint32_t pdo_missing_limit_cycles = 3;  ///< kPdoMissing after this many empty cycles
};

struct ShutdownConfig {
  /// Stop motion: targets are frozen, and the drives must show |velocity| at most this...
  std::int32_t standstill_velocity_pu_s = 1024;
  /// ...within this time, else they are quick-stopped (the drive's own ramp).
  std::int64_t standstill_timeout_ns = 2000 * kNsPerMs;
  /// Every drive must report switch on disabled within this time after the disable.
  std::int64_t disable_timeout_ns = 1500 * kNsPerMs;
};

/// What the master does when a node is lost, reboots or leaves operational while running.
enum class NodeFaultReaction : std::uint8_t {
  kQuickStopDrives,  ///< every drive quick-stops (default: no motion without the full network)
  kReportOnly,       ///< events only; the caller reacts
};

struct MasterConfig {
  /// Node map; encoders[i].counts_per_rev is the resolution 0x6001 the encoder must report;
  /// drive.pu_per_rev converts targets in radians.
  can::CanConfig can;
  StartupConfig startup;
  CycleConfig cycle;
  DriveCommanderConfig drive;
  ShutdownConfig shutdown;
  NodeFaultReaction node_fault_reaction = NodeFaultReaction::kQuickStopDrives;
  /// The tracking receiver on can.nodes.receiver_node (default: none expected).
  ReceiverLinkConfig receiver;
};

/// Empty when usable, else a message naming the field ("startup.heartbeat_producer_ms: ...").
std::string validate(const MasterConfig& config);

}  // namespace zenith::ctl::canopen
