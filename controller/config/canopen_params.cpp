// The tables: one line per key. A range here is the only one the file's reader knows; the docs
// table and the example are generated from these lines.
#include "controller/config/canopen_params.hpp"

#include <fmt/format.h>

#include <array>

namespace zenith::ctl::params {
namespace {

constexpr Range kTimeout = Range::above(0.0, kMaxDurationMs);
constexpr Range kWait = Range::at_least(0.0, kMaxDurationMs);
constexpr double kU16 = 0xFFFF;
constexpr double kU32 = 0xFFFFFFFF;

using E = can::EncoderScaling;
const std::array<Param<E>, 2> kEncoder{{
    {"counts_per_rev", Unit::kCount,
     Range::at_least(can::kMinEncoderCountsPerRev, can::kMaxEncoderCountsPerRev),
     "0x6001, single-turn resolution", &E::counts_per_rev},
    {"zero_offset_counts", Unit::kCount, Range::at_least(0.0, can::kMaxEncoderCountsPerRev - 1),
     "count at β = 0; below counts_per_rev", &E::zero_offset_counts},
}};

using D = can::DriveScaling;
const std::array<Param<D>, 1> kDriveScaling{{
    {"pu_per_rev", Unit::kCount, Range::at_least(1.0, can::kMaxDrivePuPerRev),
     "drive position units per joint revolution", &D::pu_per_rev},
}};

using Sdo = canopen::SdoTiming;
const std::array<Param<Sdo>, 2> kSdo{{
    {"response_timeout_ms", Unit::kMsAsNs, kTimeout, "per attempt", &Sdo::response_timeout_ns},
    {"retries", Unit::kCount, Range::at_least(0.0, 10.0), "attempts = retries + 1", &Sdo::retries},
}};

using St = canopen::StartupConfig;
const std::array<Param<St>, 12> kStartup{{
    {"boot_timeout_ms", Unit::kMsAsNs, kTimeout, "boot-up after NMT reset communication",
     &St::boot_timeout_ns},
    {"operational_timeout_ms", Unit::kMsAsNs, kTimeout, "operational heartbeat after NMT start",
     &St::operational_timeout_ns},
    {"max_boot_ups_per_node", Unit::kCount, Range::at_least(1.0, 100.0),
     "then the node is unstable", &St::max_boot_ups_per_node},
    {"heartbeat_producer_ms", Unit::kWholeMs, Range::at_least(1.0, kU16), "0x1017 on every node",
     &St::heartbeat_producer_ms},
    {"heartbeat_timeout_factor", Unit::kCount, Range::at_least(2.0, 100.0),
     "consumer timeout = factor × producer time", &St::heartbeat_timeout_factor},
    {"encoder_cyclic_timer_ms", Unit::kWholeMs, Range::at_least(1.0, kU16), "0x6200",
     &St::encoder_cyclic_timer_ms},
    // CiA 301: 241..251 reserved, 252/253 RTR-only (nothing sent here).
    {"encoder_transmission_type", Unit::kCount,
     Range::with_gap(1.0, 255.0, 241.0, 253.0,
                     "1..240 (every n SYNCs) or 254/255 (on the encoder's timer)"),
     "0x1800:02; 254/255: on the encoder's timer", &St::encoder_transmission_type},
    {"following_error_window_pu", Unit::kCount, Range::at_least(0.0, kU32), "0x6065",
     &St::following_error_window_pu},
    {"following_error_timeout_ms", Unit::kWholeMs, Range::at_least(0.0, kU16), "0x6066",
     &St::following_error_timeout_ms},
    {"rpdo_timeout_ms", Unit::kWholeMs, Range::at_least(1.0, kU16),
     "0x1400:05, the drive quick-stops after it", &St::rpdo_timeout_ms},
    {"mode_display_reads", Unit::kCount, Range::at_least(1.0, 255.0),
     "reads of 0x6061 after 0x6060 = 8", &St::mode_display_reads},
    {"mode_display_reread_ms", Unit::kMsAsNs, kWait, "between those reads",
     &St::mode_display_reread_ns},
}};

using C = canopen::CycleConfig;
const std::array<Param<C>, 2> kCycle{{
    {"sync_counter_overflow", Unit::kCount, Range::with_gap(0.0, 240.0, 1.0, 1.0, "0 or 2..240"),
     "0: SYNC without counter", &C::sync_counter_overflow},
    {"pdo_missing_limit_cycles", Unit::kCount, Range::at_least(0.0, kMaxCycles),
     "missing-PDO event after this many empty cycles; 0: never", &C::pdo_missing_limit_cycles},
}};

using Dc = canopen::DriveCommanderConfig;
const std::array<Param<Dc>, 5> kDriveCommander{{
    {"state_timeout_ms", Unit::kMsAsNs, kTimeout, "each enable step, each fault-reset attempt",
     &Dc::state_timeout_ns},
    {"quick_stop_wait_ms", Unit::kMsAsNs, kWait, "quick stop active before disable voltage",
     &Dc::quick_stop_wait_ns},
    {"disable_timeout_ms", Unit::kMsAsNs, kTimeout, "graceful disable before disable voltage",
     &Dc::disable_timeout_ns},
    {"fault_reset_attempts", Unit::kCount, Range::at_least(1.0, 100.0),
     "fault-reset attempts before the reset fails", &Dc::fault_reset_attempts},
    {"max_target_step_pu", Unit::kCount, Range::at_least(0.0, kU32),
     "largest target change per call; 0: no limit", &Dc::max_target_step_pu},
}};

using Sh = canopen::ShutdownConfig;
const std::array<Param<Sh>, 3> kShutdown{{
    {"standstill_velocity_pu_s", Unit::kPuPerS, Range::at_least(0.0, 0x7FFFFFFF),
     "standstill threshold after stop", &Sh::standstill_velocity_pu_s},
    {"standstill_timeout_ms", Unit::kMsAsNs, kWait, "else the drives quick-stop",
     &Sh::standstill_timeout_ns},
    {"disable_timeout_ms", Unit::kMsAsNs, kTimeout, "switch on disabled after the disable",
     &Sh::disable_timeout_ns},
}};

using Rx = canopen::ReceiverLinkConfig;
const std::array<Param<Rx>, 2> kReceiver{{
    {"expected",
     Unit::kFlag,
     {},
     "a tracking receiver on nodes.receiver: NMT-started beside the start-up (which does not wait "
     "for it), its TPDO1 decoded for the tracker",
     &Rx::expected},
    {"lost_timeout_ms", Unit::kMsAsNs, kTimeout,
     "no TPDO for this long: receiver lost (program track), not a node fault",
     &Rx::lost_timeout_ns},
}};

std::string ids_text(const std::array<std::uint8_t, can::kLegCount>& ids, bool hex) {
  return hex ? fmt::format("[0x{:02X}, 0x{:02X}, 0x{:02X}]", ids[0], ids[1], ids[2])
             : fmt::format("[{}, {}, {}]", ids[0], ids[1], ids[2]);
}

std::string_view range_name(can::AngleRange r) {
  return r == can::AngleRange::kPlusMinusPi ? "plus_minus_pi" : "zero_to_two_pi";
}

std::string_view reaction_name(canopen::NodeFaultReaction r) {
  return r == canopen::NodeFaultReaction::kReportOnly ? "report_only" : "quick_stop_drives";
}

}  // namespace

std::span<const Param<can::EncoderScaling>> encoder_params() { return kEncoder; }
std::span<const Param<can::DriveScaling>> drive_scaling_params() { return kDriveScaling; }
std::span<const Param<canopen::SdoTiming>> sdo_params() { return kSdo; }
std::span<const Param<canopen::StartupConfig>> startup_params() { return kStartup; }
std::span<const Param<canopen::CycleConfig>> cycle_params() { return kCycle; }
std::span<const Param<canopen::DriveCommanderConfig>> drive_commander_params() {
  return kDriveCommander;
}
std::span<const Param<canopen::ShutdownConfig>> shutdown_params() { return kShutdown; }
std::span<const Param<canopen::ReceiverLinkConfig>> receiver_params() { return kReceiver; }

std::vector<DocRow> canopen_rows(const canopen::MasterConfig& m) {
  const std::string ids_range = fmt::format("3 node ids, {}..{}", kMinNodeId, kMaxNodeId);
  std::vector<DocRow> rows = {
      {"nodes.drives", ids_range, ids_text(m.can.nodes.drive_nodes, false), "legs 1..3"},
      {"nodes.encoders", ids_range, ids_text(m.can.nodes.encoder_nodes, true),
       "legs 1..3; all six ids distinct, none the tracking receiver's 0x21"},
      {"nodes.receiver", fmt::format("node id, {}..{}", kMinNodeId, kMaxNodeId),
       fmt::format("0x{:02X}", m.can.nodes.receiver_node),
       "the tracking receiver's (used when receiver.expected)"},
      {"encoders", "a list of 3 mappings (legs 1..3) or one mapping for all three", "",
       "each leg's encoder"}};
  // The docs give the first encoder's values: the defaults are alike.
  append_rows(rows, encoder_params(), m.can.encoders[0], "encoders.");
  rows.push_back({"encoders.range", "`plus_minus_pi` \\| `zero_to_two_pi`",
                  std::string(range_name(m.can.encoders[0].range)),
                  "β returned in (−π, π] or [0, 2π)"});
  append_rows(rows, drive_scaling_params(), m.can.drive, "drive.");
  append_rows(rows, sdo_params(), m.startup.sdo, "startup.sdo.");
  append_rows(rows, startup_params(), m.startup, "startup.");
  append_rows(rows, cycle_params(), m.cycle, "cycle.");
  append_rows(rows, drive_commander_params(), m.drive, "drive_commander.");
  append_rows(rows, shutdown_params(), m.shutdown, "shutdown.");
  append_rows(rows, receiver_params(), m.receiver, "receiver.");
  rows.push_back({"node_fault_reaction", "`quick_stop_drives` \\| `report_only`",
                  std::string(reaction_name(m.node_fault_reaction)),
                  "a node lost or rebooted while running"});
  return rows;
}

std::string check_canopen_ranges(const canopen::MasterConfig& m) {
  for (std::size_t i = 0; i < m.can.encoders.size(); ++i) {
    const std::string prefix = fmt::format("encoders[{}].", i);
    if (std::string e = check_ranges(encoder_params(), m.can.encoders[i], prefix); !e.empty()) {
      return e;
    }
  }
  for (std::string e : {check_ranges(drive_scaling_params(), m.can.drive, "drive."),
                        check_ranges(sdo_params(), m.startup.sdo, "startup.sdo."),
                        check_ranges(startup_params(), m.startup, "startup."),
                        check_ranges(cycle_params(), m.cycle, "cycle."),
                        check_ranges(drive_commander_params(), m.drive, "drive_commander."),
                        check_ranges(shutdown_params(), m.shutdown, "shutdown."),
                        check_ranges(receiver_params(), m.receiver, "receiver.")}) {
    if (!e.empty()) return e;
  }
  return {};
}

}  // namespace zenith::ctl::params
