// canopen: the master's installation, start-up values, cycle, drive commander and shutdown. The
// keys, units and ranges are the tables of canopen_params.hpp; here are the lists, the choices and
// the checks across keys.
#include <fmt/format.h>

#include <array>
#include <optional>

#include "controller/config/acu_sections.hpp"
#include "controller/config/canopen_params.hpp"

namespace zenith::ctl::acu_yaml {
namespace {

using Ids = std::array<std::uint8_t, can::kLegCount>;
using IdLocs = std::array<std::optional<Loc>, can::kLegCount>;

void read_ids(const YamlReader& r, const Entry& e, Ids& ids, IdLocs& locs) {
  const auto items = r.list(e.value, e.loc);
  if (items.size() != ids.size()) r.expected(e.value, e.loc, "a list of 3 node ids (legs 1..3)");
  for (std::size_t i = 0; i < ids.size(); ++i) {
    ids[i] = static_cast<std::uint8_t>(
        r.integer(items[i].value, items[i].loc, params::kMinNodeId, params::kMaxNodeId));
    locs[i] = items[i].loc;
  }
}

// Six distinct ids: reported at the one given in the file (the later one when both are).
void read_nodes(const Fields& f, const Entry& section, can::NodeMap& nodes) {
  const YamlReader& r = f.reader();
  IdLocs drive_locs;
  IdLocs encoder_locs;
  f.read(
      section,
      {Fields::custom("drives",
                      [&](const Entry& e) { read_ids(r, e, nodes.drive_nodes, drive_locs); }),
       Fields::custom("encoders",
                      [&](const Entry& e) { read_ids(r, e, nodes.encoder_nodes, encoder_locs); }),
       Fields::custom("receiver", [&](const Entry& e) {
         nodes.receiver_node = static_cast<std::uint8_t>(
             r.integer(e.value, e.loc, params::kMinNodeId, params::kMaxNodeId));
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
  std::vector<Fields::Field> fields = f.params(params::encoder_params(), s);
  fields.push_back(Fields::custom("range", [&](const Entry& e) {
    s.range = r.choice(e.value, e.loc, {"plus_minus_pi", "zero_to_two_pi"}) == "plus_minus_pi"
                  ? can::AngleRange::kPlusMinusPi
                  : can::AngleRange::kZeroToTwoPi;
  }));
  const auto given = f.read(section, fields);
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
  f.read(section, f.params(params::sdo_params(), s));
}

void read_startup(const Fields& f, const Entry& section, canopen::StartupConfig& s) {
  std::vector<Fields::Field> fields = {f.section("sdo", read_sdo, s.sdo)};
  for (Fields::Field& scalar : f.params(params::startup_params(), s)) {
    fields.push_back(std::move(scalar));
  }
  f.read(section, fields);
}

void read_cycle(const Fields& f, const Entry& section, canopen::CycleConfig& c) {
  f.read(section, f.params(params::cycle_params(), c));
}

void read_drive(const Fields& f, const Entry& section, can::DriveScaling& d) {
  f.read(section, f.params(params::drive_scaling_params(), d));
}

void read_drive_commander(const Fields& f, const Entry& section, canopen::DriveCommanderConfig& d) {
  f.read(section, f.params(params::drive_commander_params(), d));
}

void read_shutdown(const Fields& f, const Entry& section, canopen::ShutdownConfig& s) {
  f.read(section, f.params(params::shutdown_params(), s));
}

void read_receiver(const Fields& f, const Entry& section, canopen::ReceiverLinkConfig& c) {
  f.read(section, f.params(params::receiver_params(), c));
}

}  // namespace

void read_canopen(const Fields& f, const Entry& section, canopen::MasterConfig& m) {
  const YamlReader& r = f.reader();
  f.read(section,
         {f.section("nodes", read_nodes, m.can.nodes),
          f.section("encoders", read_encoders, m.can.encoders),
          f.section("drive", read_drive, m.can.drive),
          f.section("startup", read_startup, m.startup), f.section("cycle", read_cycle, m.cycle),
          f.section("drive_commander", read_drive_commander, m.drive),
          f.section("shutdown", read_shutdown, m.shutdown),
          f.section("receiver", read_receiver, m.receiver),
          Fields::custom("node_fault_reaction", [&](const Entry& e) {
            m.node_fault_reaction =
                r.choice(e.value, e.loc, {"quick_stop_drives", "report_only"}) == "report_only"
                    ? canopen::NodeFaultReaction::kReportOnly
                    : canopen::NodeFaultReaction::kQuickStopDrives;
          })});
}

}  // namespace zenith::ctl::acu_yaml
