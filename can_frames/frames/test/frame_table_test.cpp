// The frame table itself, and the codecs against it: every signal of every frame type is
// written at its boundaries into a valid frame; the frame must decode and re-encode to the
// same bytes (so each codec reads and writes every signal where the table puts it), and
// one step outside the range must be kBadValue at the signal's byte.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "can_frames/frames/bus_messages.hpp"
#include "can_frames/frames/frame_check.hpp"
#include "can_frames/frames/signal_codec.hpp"
#include "can_frames/frames/test/frame_examples.hpp"

namespace zenith::can {
namespace {

using testing::base_frame;
using testing::decode_as;
using testing::kAllFrameTypes;

TEST(FrameTable, IsConsistent) { EXPECT_EQ(frame_table_error(), ""); }

TEST(FrameTable, IsInFrameTypeOrderAndNamesAreUnique) {
  std::set<std::string_view> names;
  for (FrameType type : kAllFrameTypes) {
    EXPECT_EQ(frame_spec(type).type, type);
    EXPECT_TRUE(names.insert(frame_spec(type).name).second) << frame_spec(type).name;
  }
}

TEST(FrameTable, LengthsAreTheOnesCanopenFixes) {
  const std::pair<FrameType, std::pair<int, int>> expected[] = {
      {FrameType::kNmt, {2, 2}},
      {FrameType::kSync, {0, 1}},
      {FrameType::kEmergency, {8, 8}},
      {FrameType::kHeartbeat, {1, 1}},
      {FrameType::kSdoUploadRequest, {8, 8}},
      {FrameType::kEncoderPosition, {4, 4}},
      {FrameType::kDriveCommand, {6, 6}},
      {FrameType::kDriveStatus, {6, 6}},
      {FrameType::kDriveVelocity, {8, 8}},
      {FrameType::kReceiverLevel, {6, 6}},
  };
  for (const auto& [type, len] : expected) {
    EXPECT_EQ(frame_spec(type).min_len, len.first) << frame_spec(type).name;
    EXPECT_EQ(frame_spec(type).max_len, len.second) << frame_spec(type).name;
  }
}

TEST(FrameTable, ObjectIndicesOfThePdos) {
  EXPECT_EQ(signal_of(FrameType::kEncoderPosition, "position").object_index, 0x6004);
  EXPECT_EQ(signal_of(FrameType::kDriveCommand, "controlword").object_index, 0x6040);
  EXPECT_EQ(signal_of(FrameType::kDriveCommand, "target_position").object_index, 0x607A);
  EXPECT_EQ(signal_of(FrameType::kDriveStatus, "statusword").object_index, 0x6041);
  EXPECT_EQ(signal_of(FrameType::kDriveStatus, "position_actual").object_index, 0x6064);
  EXPECT_EQ(signal_of(FrameType::kDriveVelocity, "velocity_actual").object_index, 0x606C);
  EXPECT_EQ(signal_of(FrameType::kDriveVelocity, "following_error").object_index, 0x60F4);
  EXPECT_EQ(signal_of(FrameType::kReceiverLevel, "level").object_index, 0x2100);
  EXPECT_EQ(signal_of(FrameType::kReceiverLevel, "cn0").object_index, 0x2101);
  EXPECT_EQ(signal_of(FrameType::kReceiverLevel, "locked").object_index, 0x2102);
  EXPECT_EQ(signal_of(FrameType::kReceiverLevel, "counter").object_index, 0x2103);
}

TEST(FrameTable, BusMessagesHaveUniqueIdentifiersAndNames) {
  std::set<std::uint32_t> ids;
  std::set<std::string> names;
  const std::vector<BusMessage> messages = bus_messages(kDefaultNodeMap);
  // NMT, SYNC; EMCY, heartbeat, 2 SDO channels on 7 nodes; 1 encoder and 3 drive PDOs x 3;
  // the receiver's PDO.
  EXPECT_EQ(messages.size(), 2u + 4u * 7u + 4u * 3u + 1u);
  for (const BusMessage& m : messages) {
    EXPECT_TRUE(ids.insert(m.id).second) << m.name;
    EXPECT_TRUE(names.insert(m.name).second) << m.name;
  }
  EXPECT_TRUE(names.count("ENC1_POSITION"));
  EXPECT_TRUE(names.count("DRIVE3_VELOCITY"));
  EXPECT_TRUE(names.count("RCV_LEVEL"));
  EXPECT_TRUE(names.count("RCV_HEARTBEAT"));
}

/// The raw value of a physical one.
std::int64_t raw_of(const SignalSpec& s, double physical) {
  return std::llround((physical - s.offset) / s.scale);
}

/// Raw values to write: min and max, and every value of an exhaustive table.
std::vector<std::int64_t> boundary_values(const SignalSpec& s) {
  std::vector<std::int64_t> raws{raw_of(s, s.min), raw_of(s, s.max)};
  if (s.values_exhaustive) {
    for (const ValueName& v : s.values) raws.push_back(v.value);
  }
  return raws;
}

bool is_multiplexor(const FrameSpec& f, const SignalSpec& s) {
  return f.mux_value >= 0 && &s == &f.signals[0];
}

TEST(FrameTable, EverySignalRoundTripsAtItsBoundaries) {
  int checked = 0;
  for (FrameType type : kAllFrameTypes) {
    const FrameSpec& spec = frame_spec(type);
    for (const SignalSpec& s : spec.signals) {
      if (is_multiplexor(spec, s)) continue;  // changes the frame type: see MalformedInput
      for (std::int64_t raw : boundary_values(s)) {
        CanFrame frame = base_frame(type);
        put_value(frame, s, raw);
        // e = 0 starts a segmented SDO transfer: unsupported, checked in MalformedInput.
        if (s.name == "e" && raw == 0) continue;
        const AnyFrame any = decode_any(frame, kDefaultNodeMap);
        ASSERT_TRUE(any.known) << spec.name;
        ASSERT_EQ(any.type, type) << spec.name << "." << s.name << " = " << raw;
        ASSERT_EQ(any.result, DecodeResult{}) << spec.name << "." << s.name << " = " << raw;
        EXPECT_EQ(get_value(frame, s), raw) << spec.name << "." << s.name;
        EXPECT_EQ(encode_any(any.value), frame) << spec.name << "." << s.name << " = " << raw;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 93);  // 2 per signal, + exhaustive tables, - e = 0
}

TEST(FrameTable, OneStepOutsideASignalsRangeIsABadValueAtItsByte) {
  int checked = 0;
  for (FrameType type : kAllFrameTypes) {
    const FrameSpec& spec = frame_spec(type);
    for (const SignalSpec& s : spec.signals) {
      const double raw_max = std::ldexp(1.0, s.length_bits - (s.is_signed ? 1 : 0)) - 1.0;
      const double raw_min = s.is_signed ? -raw_max - 1.0 : 0.0;
      std::vector<std::int64_t> outside;
      const std::int64_t min = raw_of(s, s.min);
      const std::int64_t max = raw_of(s, s.max);
      if (static_cast<double>(min) > raw_min) outside.push_back(min - 1);
      if (static_cast<double>(max) < raw_max) outside.push_back(max + 1);
      if (s.values_exhaustive) {  // gaps inside [min, max]
        for (auto raw = static_cast<std::int64_t>(s.min); raw <= static_cast<std::int64_t>(s.max);
             ++raw) {
          if (!detail::in_value_table(s, static_cast<std::uint64_t>(raw))) {
            outside.push_back(raw);
            break;
          }
        }
      }
      for (std::int64_t raw : outside) {
        CanFrame frame = base_frame(type);
        put_value(frame, s, raw);
        const DecodeResult expected{DecodeStatus::kBadValue,
                                    static_cast<std::int8_t>(s.start_bit / 8)};
        EXPECT_EQ(decode_as(type, frame), expected) << spec.name << "." << s.name << " = " << raw;
        EXPECT_EQ(decode_any(frame, kDefaultNodeMap).result, expected)
            << spec.name << "." << s.name << " = " << raw;
        ++checked;
      }
    }
  }
  // NMT command (below, above, gap), NMT node, SYNC counter (both), heartbeat (above, gap),
  // receiver status bits 3..7.
  EXPECT_EQ(checked, 9);
}

}  // namespace
}  // namespace zenith::can
