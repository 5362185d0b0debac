// The checks every decoder makes, driven by the frame table: flags, identifier, length, and
// each present signal against its [min, max] and (where exhaustive) its value table. Internal
// to the codecs; the frame-specific checks (SDO specifiers) live with each codec.
#pragma once

#include <cstdint>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/frames/canopen_ids.hpp"
#include "can_frames/frames/decode_status.hpp"
#include "can_frames/frames/frame_spec.hpp"
#include "can_frames/frames/signal_codec.hpp"

namespace zenith::can::detail {

/// Flags, identifier and length. On kOk, `node` is the frame's node id (0 for fixed ids).
constexpr DecodeResult check_envelope(const CanFrame& f, const FrameSpec& spec,
                                      std::uint8_t& node) noexcept {
  if ((f.flags & (kFlagExtended | kFlagError)) != 0 || f.id > kStandardIdMask) {
    return {DecodeStatus::kWrongId};
  }
  if (spec.plus_node) {
    if (function_code_of(f.id) != spec.id_base || !is_node_id(node_of(f.id))) {
      return {DecodeStatus::kWrongId};
    }
  } else if (f.id != spec.id_base) {
    return {DecodeStatus::kWrongId};
  }
  // A remote request carries no data; Zenith uses neither RTR PDOs nor node guarding.
  if ((f.flags & kFlagRtr) != 0) return {DecodeStatus::kUnsupported};
  if (f.len < spec.min_len || f.len > spec.max_len) return {DecodeStatus::kWrongLength};
  node = spec.plus_node ? node_of(f.id) : 0;
  return {};
}

constexpr bool in_value_table(const SignalSpec& s, std::uint64_t raw) noexcept {
  for (const ValueName& v : s.values) {
    if (v.value == raw) return true;
  }
  return false;
}

/// Every signal present in the frame within its range and, if exhaustive, its value table.
constexpr DecodeResult check_values(const CanFrame& f, const FrameSpec& spec) noexcept {
  for (const SignalSpec& s : spec.signals) {
    if (!signal_present(f, s)) continue;
    const double physical = get_physical(f, s);
    if (physical < s.min || physical > s.max ||
        (s.values_exhaustive && !in_value_table(s, get_raw(f, s)))) {
      return {DecodeStatus::kBadValue, static_cast<std::int8_t>(s.start_bit / 8)};
    }
  }
  return {};
}

constexpr DecodeResult check_frame(const CanFrame& f, const FrameSpec& spec,
                                   std::uint8_t& node) noexcept {
  const DecodeResult envelope = check_envelope(f, spec, node);
  return envelope.ok() ? check_values(f, spec) : envelope;
}

/// A frame with the table's identifier (base + node) and full length, data zeroed.
constexpr CanFrame frame_for(const FrameSpec& spec, std::uint8_t node) noexcept {
  CanFrame f;
  f.id = spec.plus_node ? (spec.id_base + (node & kNodeIdMask)) : spec.id_base;
  f.len = spec.max_len;
  return f;
}

}  // namespace zenith::can::detail
