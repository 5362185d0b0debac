#include "can_frames/frames/doc_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <vector>

#include "can_frames/frames/bus_messages.hpp"
#include "can_frames/frames/describe.hpp"
#include "can_frames/frames/frame_table.hpp"

namespace zenith::can {
namespace {

std::string number(double v) {
  if (std::floor(v) == v && std::fabs(v) < 9007199254740992.0) {
    return fmt::format("{}", static_cast<long long>(v));
  }
  return fmt::format("{}", v);
}

std::string_view direction_text(Direction d) {
  switch (d) {
    case Direction::kAcuBroadcast:
      return "ACU → nodes";
    case Direction::kAcuToNode:
      return "ACU → node";
    case Direction::kNodeToAcu:
      return "node → ACU";
  }
  return "";
}

std::string roles_text(std::uint8_t roles) {
  std::vector<std::string_view> names;
  if ((roles & kRoleDrives) != 0) names.push_back("drives");
  if ((roles & kRoleEncoders) != 0) names.push_back("encoders");
  if ((roles & kRoleReceiver) != 0) names.push_back("the receiver");
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " and " : ", ";
    out += names[i];
  }
  return out;
}

std::string length_text(const FrameSpec& f) {
  if (f.min_len != f.max_len) return fmt::format("{} or {} bytes", f.min_len, f.max_len);
  return fmt::format("{} byte{}", f.max_len, f.max_len == 1 ? "" : "s");
}

/// The table's descriptions are phrases (they also go into DBC comments); here they open a
/// sentence.
std::string sentence(std::string_view phrase) {
  std::string out(phrase);
  if (!out.empty() && out[0] >= 'a' && out[0] <= 'z')
    out[0] = static_cast<char>(out[0] - 'a' + 'A');
  return out;
}

std::string id_text(const FrameSpec& f, const NodeMap& nodes) {
  if (!f.plus_node) return fmt::format("0x{:03X}", f.id_base);
  std::vector<std::string> concrete;
  for (const BusMessage& m : bus_messages(nodes)) {
    if (m.frames[0]->message_name == f.message_name) {
      concrete.push_back(fmt::format("{} 0x{:03X}", node_name(nodes, m.node), m.id));
    }
  }
  return fmt::format("0x{:03X} + node ({})", f.id_base, fmt::join(concrete, ", "));
}

std::string type_text(const SignalSpec& s) {
  return fmt::format("{}{}", s.is_signed ? 'i' : 'u', s.length_bits);
}

std::string object_text(const SignalSpec& s) {
  if (s.object_index == 0) return "";
  return fmt::format("0x{:04X}:{:02X}", s.object_index, s.object_subindex);
}

void write_nodes(std::string& out, const CanConfig& config) {
  out += "## Nodes\n\n";
  out += "`NodeMap` (`can_frames/frames/node_map.hpp`); legs are numbered as in DESIGN.md §2.\n\n";
  out += "| name | device | leg | node id |\n|---|---|---|---|\n";
  out += fmt::format("| {} | the controller: NMT master, SYNC producer, SDO client | | |\n",
                     kAcuNodeName);
  for (int i = 0; i < kLegCount; ++i) {
    const std::uint8_t n = config.nodes.drive_nodes[i];
    out += fmt::format("| {} | CiA 402 drive of lower joint α{} | {} | {} (0x{:02X}) |\n",
                       node_name(config.nodes, n), i + 1, i + 1, n, n);
  }
  for (int i = 0; i < kLegCount; ++i) {
    const std::uint8_t n = config.nodes.encoder_nodes[i];
    out += fmt::format("| {} | CiA 406 encoder of upper joint β{} | {} | {} (0x{:02X}) |\n",
                       node_name(config.nodes, n), i + 1, i + 1, n, n);
  }
  const std::uint8_t r = config.nodes.receiver_node;
  out += fmt::format("| {} | tracking receiver: beacon level, C/N0 and lock | | {} (0x{:02X}) |\n",
                     node_name(config.nodes, r), r, r);
  out += "\nNode ids must be 1..127 and distinct (`validate(NodeMap)`).\n\n";
}

void write_scaling(std::string& out, const CanConfig& config) {
  const EncoderScaling& e = config.encoders[0];
  out += "## Scaling\n\n";
  out += "`can_frames/frames/scaling.hpp`; `validate(CanConfig)` names the offending field.\n\n";
  out += "| field | default | valid | meaning |\n|---|---|---|---|\n";
  out += fmt::format(
      "| `encoders[i].counts_per_rev` | {} | {}..{} | encoder resolution 0x6001, counts per "
      "revolution (12 to 19 bits single-turn) |\n",
      e.counts_per_rev, kMinEncoderCountsPerRev, kMaxEncoderCountsPerRev);
  out += fmt::format(
      "| `encoders[i].zero_offset_counts` | {} | < counts_per_rev | the count the encoder "
      "reads at β = 0 |\n",
      e.zero_offset_counts);
  out += fmt::format("| `encoders[i].range` | {} | | range of β: (−π, π] or [0, 2π) |\n",
                     e.range == AngleRange::kPlusMinusPi ? "`kPlusMinusPi`" : "`kZeroToTwoPi`");
  out += fmt::format(
      "| `drive.pu_per_rev` | {} | 1..{} | drive position units (pu) per joint revolution, "
      "after the gearbox |\n\n",
      config.drive.pu_per_rev, kMaxDrivePuPerRev);
  out +=
      "Encoder, with N = counts_per_rev and k = (position − zero_offset_counts) mod N in "
      "[0, N):\n\n"
      "- β = 2π·k/N in [0, 2π), or in (−π, π] with β = 2π·(k − N)/N when 2k > N;\n"
      "- a multi-turn value (position ≥ N) loses its turns: only position mod N counts;\n"
      "- back: position = (round(N·β/2π) + zero_offset_counts) mod N, for any finite β.\n\n";
  out += fmt::format(
      "Drive, with P = pu_per_rev: α = 2π·position/P and ω = 2π·velocity/P (velocity in pu/s); "
      "no wrap and no offset (the drive's homing sets α = 0); back, rounded to nearest and "
      "saturated to i32. With the default P one pu is {:.3g}° and the i32 range is ±{} "
      "revolutions.\n\n",
      360.0 / config.drive.pu_per_rev, 2147483648.0 / config.drive.pu_per_rev);
}

void write_rules(std::string& out) {
  out += "## Decoding\n\n";
  out +=
      "Every decoder is `noexcept`, never reads past `len`, writes its output only on `kOk` "
      "and returns a `DecodeResult` (`decode_status.hpp`):\n\n"
      "| status | when |\n|---|---|\n"
      "| `kWrongId` | extended or error frame; another function code; node outside 1..127; "
      "a fixed id that differs |\n"
      "| `kUnsupported` | a remote request (RTR); an SDO segmented or block transfer |\n"
      "| `kWrongLength` | `len` outside the frame's length (exact for all but SYNC) |\n"
      "| `kBadValue` | a signal outside [min, max] or not in its value table (NMT command, "
      "NMT state, SYNC counter 1..240, NMT node ≤ 127), or an SDO command byte of another "
      "frame type; `byte` names the data byte |\n\n"
      "Checks run in that order. Reserved SDO bits and bytes are ignored. `decode_any` "
      "classifies by function code and, for PDOs, by the node's role in the node map: a "
      "frame it cannot place is unknown, not an error.\n\n";
}

void write_messages(std::string& out, const CanConfig& config) {
  out += "## Messages on the bus\n\n";
  out += "As in `can_frames/zenith.dbc`, sorted by identifier.\n\n";
  out +=
      "| id | message | len | from | to | cycle | frame types |\n|---|---|---|---|---|---|---|\n";
  for (const BusMessage& m : bus_messages(config.nodes)) {
    std::vector<std::string> types;
    for (const FrameSpec* f : m.frames) types.push_back(std::string(f->name));
    std::string cycle = m.frames[0]->cycle_ms == 0 ? std::string("event")
                                                   : fmt::format("{} ms", m.frames[0]->cycle_ms);
    out += fmt::format("| 0x{:03X} | {} | {} | {} | {} | {} | {} |\n", m.id, m.name, m.dlc,
                       m.transmitter, fmt::join(m.receivers, ", "), cycle, fmt::join(types, ", "));
  }
  out += "\n";
}

void write_frame(std::string& out, const FrameSpec& f, const NodeMap& nodes) {
  out += fmt::format("### {}\n\n", f.name);
  out += fmt::format("{}.\n\n", sentence(f.description));
  out += fmt::format("- id: {}\n", id_text(f, nodes));
  out += fmt::format("- length: {}\n", length_text(f));
  out += fmt::format("- direction: {} ({})\n", direction_text(f.direction), roles_text(f.roles));
  if (f.mux_value >= 0) {
    out += fmt::format("- message: `*_{}`, selected by {} = {}\n", f.message_name,
                       f.signals[0].name, f.mux_value);
  }
  if (f.cycle_ms != 0) out += fmt::format("- cycle: {} ms\n", f.cycle_ms);
  out += fmt::format("- defined by: {}\n\n", f.reference);
  out +=
      "| signal | bits | type | unit | min | max | object | description |\n"
      "|---|---|---|---|---|---|---|---|\n";
  for (const SignalSpec& s : f.signals) {
    std::string description(s.description);
    if (!s.values.empty())
      description += fmt::format(" (values: [{}](#values-{}))", s.name, s.name);
    out += fmt::format("| `{}` | {}\\|{} | {} | {} | {} | {} | {} | {} |\n", s.name, s.start_bit,
                       s.length_bits, type_text(s), s.unit, number(s.min), number(s.max),
                       object_text(s), description);
  }
  out += "\n";
}

void write_values(std::string& out) {
  out += "## Value tables\n\n";
  std::vector<std::string_view> written;
  for (const FrameSpec& f : kFrameTable) {
    for (const SignalSpec& s : f.signals) {
      if (s.values.empty() || std::find(written.begin(), written.end(), s.name) != written.end()) {
        continue;
      }
      written.push_back(s.name);
      out += fmt::format("### Values: {}\n\n<a id=\"values-{}\"></a>\n\n", s.name, s.name);
      out += s.values_exhaustive ? "Only these values decode.\n\n" : "Other values decode too.\n\n";
      out += "| value | name | meaning |\n|---|---|---|\n";
      for (const ValueName& v : s.values) {
        out += fmt::format("| 0x{:0{}X} | `{}` | {} |\n", v.value, s.length_bits > 8 ? 8 : 2,
                           v.value, v.name, v.description);
      }
      out += "\n";
    }
  }
}

}  // namespace

std::string frame_reference_markdown(const CanConfig& config) {
  std::string out;
  out += "# CAN frames\n\n";
  out +=
      "Generated by `zenith-canframes` from the frame table "
      "(`can_frames/frames/frame_table.hpp`), the single source of the codecs, "
      "`can_frames/zenith.dbc` and this page. Do not edit; after changing the table, "
      "regenerate from the repository root:\n\n"
      "```\n"
      "build/default/can_frames/frames/zenith-canframes --dbc can_frames/zenith.dbc "
      "--doc docs/can-frames.md\n"
      "```\n\n";
  out +=
      "CANopen (CiA 301) at 1 Mbit/s, 11-bit identifiers, little-endian. A signal "
      "`start|length` holds bits start .. start + length − 1 of the data, bit 0 being the "
      "least significant bit of byte 0 (DBC `@1`). Node-addressed identifiers are base + "
      "node id.\n\n";
  write_nodes(out, config);
  write_scaling(out, config);
  write_rules(out);
  write_messages(out, config);
  out += "## Frame types\n\n";
  for (const FrameSpec& f : kFrameTable) write_frame(out, f, config.nodes);
  write_values(out);
  return out;
}

}  // namespace zenith::can
