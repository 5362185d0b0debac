// canopen: the master's installation, start-up values, cycle, drive commander and shutdown.
#include <fmt/format.h>

#include <array>
#include <optional>

#include "controller/config/acu_sections.hpp"

namespace zenith::ctl::acu_yaml {
namespace {

constexpr Range kTimeout = Range::above(0.0, kMaxDurationMs);
constexpr Range kWait = Range::at_least(0.0, kMaxDurationMs);
constexpr std::int64_t kU16 = 0xFFFF;
constexpr std::int64_t kU32 = 0xFFFFFFFF;

using Ids = std::array<std::uint8_t, can::kLegCount>;
using IdLocs = std::array<std::optional<Loc>, can::kLegCount>;

void read_ids(const YamlReader& r, const Entry& e, Ids& ids, IdLocs& locs) {
  const auto items = r.list(e.value, e.loc);
  if (items.size() != ids.size()) r.expected(e.value, e.loc, "a list of 3 node ids (legs 1..3)");
  for (std::size_t i = 0; i < ids.size(); ++i) {
    ids[i] = static_cast<std::uint8_t>(r.integer(items[i].value, items[i].loc, 1, 127));
    locs[i] = items[i].loc;
  }
}

// Six distinct ids: reported at the one given in the file (the later one when both are).
void read_nodes(const Fields& f, const Entry& section, can::NodeMap& nodes) {
  const YamlReader& r = f.reader();
  IdLocs drive_locs;
  IdLocs encoder_locs;
  f.read(section,
         {Fields::custom("drives",
                         [&](const Entry& e) { read_ids(r, e, nodes.drive_nodes, drive_locs); }),
          Fields::custom("encoders", [&](const Entry& e) {
            read_ids(r, e, nodes.encoder_nodes, encoder_locs);
          })});
  struct Node {
    std::uint8_t id;
    std::string path;
    const std::optional<Loc>* loc;
  };
  std::vector<Node> all;
  for (std::size_t i = 0; i < can::kLegCount; ++i) {
    all.push_back(
        {nodes.drive_nodes[i], fmt::format("{}.drives[{}]", section.loc.path, i), &drive_locs[i]});
  }
  for (std::size_t i = 0; i < can::kLegCount; ++i) {
    all.push_back({nodes.encoder_nodes[i], fmt::format("{}.encoders[{}]", section.loc.path, i),
                   &encoder_locs[i]});
  }
  for (std::size_t a = 1; a < all.size(); ++a) {
    for (std::size_t b = 0; b < a; ++b) {
      if (all[a].id != all[b].id) continue;
      const bool later_given = all[a].loc->has_value();
      const Node& here = later_given ? all[a] : all[b];
      const Node& other = later_given ? all[b] : all[a];
      const Loc at = here.loc->has_value() ? **here.loc : section.loc;
      r.fail(at, fmt::format("node id {} (0x{:02X}) is also {}{}", here.id, here.id, other.path,
                             other.loc->has_value() ? "" : " (default)"));
    }
  }
}

void read_encoder(const Fields& f, const Entry& section, can::EncoderScaling& s) {
  const YamlReader& r = f.reader();
  const auto given = f.read(
      section,
      {f.integer("counts_per_rev", s.counts_per_rev, can::kMinEncoderCountsPerRev,
                 can::kMaxEncoderCountsPerRev),
       f.integer("zero_offset_counts", s.zero_offset_counts, 0, can::kMaxEncoderCountsPerRev - 1),
       Fields::custom("range", [&](const Entry& e) {
         s.range = r.choice(e.value, e.loc, {"plus_minus_pi", "zero_to_two_pi"}) == "plus_minus_pi"
                       ? can::AngleRange::kPlusMinusPi
                       : can::AngleRange::kZeroToTwoPi;
       })});
  if (s.zero_offset_counts >= s.counts_per_rev) {
    r.fail(loc_of(given, {"zero_offset_counts", "counts_per_rev"}, section.loc),
           fmt::format("zero_offset_counts ({}) must be below counts_per_rev ({})",
                       s.zero_offset_counts, s.counts_per_rev));
  }
}

// A list of three (legs 1..3) or one mapping for all three.
void read_encoders(const Fields& f, const Entry& section,
                   std::array<can::EncoderScaling, can::kLegCount>& encoders) {
  const YamlReader& r = f.reader();
  if (section.value.IsSequence()) {
    const auto items = r.list(section.value, section.loc);
    if (items.size() != encoders.size()) {
      r.expected(section.value, section.loc, "a list of 3 encoder mappings (legs 1..3)");
    }
    for (std::size_t i = 0; i < encoders.size(); ++i) read_encoder(f, items[i], encoders[i]);
    return;
  }
  if (!section.value.IsNull() && !section.value.IsMap()) {
    r.expected(section.value, section.loc,
               "a list of 3 encoder mappings or one mapping for all three");
  }
  can::EncoderScaling all = encoders[0];
  read_encoder(f, section, all);
  encoders.fill(all);
}

void read_sdo(const Fields& f, const Entry& section, canopen::SdoTiming& s) {
  f.read(section, {f.ms_as_ns("response_timeout_ms", s.response_timeout_ns, kTimeout),
                   f.integer("retries", s.retries, 0, 10)});
}

void read_startup(const Fields& f, const Entry& section, canopen::StartupConfig& s) {
  const YamlReader& r = f.reader();
  f.read(section, {f.section("sdo", read_sdo, s.sdo),
                   f.ms_as_ns("boot_timeout_ms", s.boot_timeout_ns, kTimeout),
                   f.ms_as_ns("operational_timeout_ms", s.operational_timeout_ns, kTimeout),
                   f.integer("max_boot_ups_per_node", s.max_boot_ups_per_node, 1, 100),
                   f.integer("heartbeat_producer_ms", s.heartbeat_producer_ms, 1, kU16),
                   f.integer("heartbeat_timeout_factor", s.heartbeat_timeout_factor, 2, 100),
                   f.integer("encoder_cyclic_timer_ms", s.encoder_cyclic_timer_ms, 1, kU16),
                   Fields::custom("encoder_transmission_type",
                                  [&](const Entry& e) {
                                    // CiA 301: 241..251 reserved, 252/253 RTR-only (nothing sent
                                    // here).
                                    const auto t = r.integer(e.value, e.loc, 1, 255);
                                    if (t > 240 && t < 254) {
                                      r.expected(
                                          e.value, e.loc,
                                          "1..240 (every n SYNCs) or 254/255 (on the encoder's "
                                          "timer)");
                                    }
                                    s.encoder_transmission_type = static_cast<std::uint8_t>(t);
                                  }),
                   f.integer("following_error_window_pu", s.following_error_window_pu, 0, kU32),
                   f.integer("following_error_timeout_ms", s.following_error_timeout_ms, 0, kU16),
                   f.integer("rpdo_timeout_ms", s.rpdo_timeout_ms, 1, kU16),
                   f.integer("mode_display_reads", s.mode_display_reads, 1, 255),
                   f.ms_as_ns("mode_display_reread_ms", s.mode_display_reread_ns, kWait)});
}

void read_cycle(const Fields& f, const Entry& section, canopen::CycleConfig& c) {
  const YamlReader& r = f.reader();
  f.read(section,
         {Fields::custom("sync_counter_overflow",
                         [&](const Entry& e) {
                           const auto v = r.integer(e.value, e.loc, 0, 240);
                           if (v == 1) r.expected(e.value, e.loc, "0 or 2..240");
                           c.sync_counter_overflow = static_cast<std::uint8_t>(v);
                         }),
          f.integer("pdo_missing_limit_cycles", c.pdo_missing_limit_cycles, 0, kMaxCycles)});
}

void read_drive_commander(const Fields& f, const Entry& section, canopen::DriveCommanderConfig& d) {
  f.read(section, {f.ms_as_ns("state_timeout_ms", d.state_timeout_ns, kTimeout),
                   f.ms_as_ns("quick_stop_wait_ms", d.quick_stop_wait_ns, kWait),
                   f.ms_as_ns("disable_timeout_ms", d.disable_timeout_ns, kTimeout),
                   f.integer("fault_reset_attempts", d.fault_reset_attempts, 1, 100),
                   f.integer("max_target_step_pu", d.max_target_step_pu, 0, kU32)});
}

void read_shutdown(const Fields& f, const Entry& section, canopen::ShutdownConfig& s) {
  f.read(section, {f.integer("standstill_velocity_pu_s", s.standstill_velocity_pu_s, 0, 0x7FFFFFFF),
                   f.ms_as_ns("standstill_timeout_ms", s.standstill_timeout_ns, kWait),
                   f.ms_as_ns("disable_timeout_ms", s.disable_timeout_ns, kTimeout)});
}

}  // namespace

void read_canopen(const Fields& f, const Entry& section, canopen::MasterConfig& m) {
  const YamlReader& r = f.reader();
  f.read(section,
         {f.section("nodes", read_nodes, m.can.nodes),
          f.section("encoders", read_encoders, m.can.encoders),
          Fields::custom("drive",
                         [&](const Entry& e) {
                           f.read(e, {f.integer("pu_per_rev", m.can.drive.pu_per_rev, 1,
                                                can::kMaxDrivePuPerRev)});
                         }),
          f.section("startup", read_startup, m.startup), f.section("cycle", read_cycle, m.cycle),
          f.section("drive_commander", read_drive_commander, m.drive),
          f.section("shutdown", read_shutdown, m.shutdown),
          Fields::custom("node_fault_reaction", [&](const Entry& e) {
            m.node_fault_reaction =
                r.choice(e.value, e.loc, {"quick_stop_drives", "report_only"}) == "report_only"
                    ? canopen::NodeFaultReaction::kReportOnly
                    : canopen::NodeFaultReaction::kQuickStopDrives;
          })});
}

}  // namespace zenith::ctl::acu_yaml
