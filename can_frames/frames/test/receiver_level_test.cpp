// The tracking receiver's TPDO1: level, C/N0, status bits and counter from hand-written bytes,
// its node in the node map, and the errors of frames that are not one.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "can_frames/frames/describe.hpp"
#include "can_frames/frames/test/frame_examples.hpp"

namespace zenith::can {
namespace {

using testing::make_frame;

TEST(ReceiverLevel, DecodesLevelCn0StatusBitsAndCounter) {
  // -120.5 dBm, 38.25 dB-Hz, locked, not yet valid, interference, measurement 200.
  const CanFrame f = make_frame(0x1A1, {0xEE, 0xD0, 0xF1, 0x0E, 0x05, 0xC8});
  ReceiverLevel r;
  ASSERT_EQ(decode(f, r), DecodeResult{});
  EXPECT_EQ(r.node, 0x21);
  EXPECT_EQ(r.level_centi_dbm, -12050);
  EXPECT_EQ(r.cn0_centi_dbhz, 3825);
  EXPECT_TRUE(r.locked);
  EXPECT_FALSE(r.level_valid);
  EXPECT_TRUE(r.interference);
  EXPECT_EQ(r.counter, 200);
  EXPECT_EQ(receiver_status_bits(r), 0x05);
  const AnyFrame any = decode_any(f, kDefaultNodeMap);
  ASSERT_TRUE(std::holds_alternative<ReceiverLevel>(any.value));
  EXPECT_EQ(std::get<ReceiverLevel>(any.value), r);
}

TEST(ReceiverLevel, EveryStatusCombinationRoundTrips) {
  std::vector<ReceiverLevel> values;
  for (int bits = 0; bits < 8; ++bits) {
    for (std::int16_t level : {std::numeric_limits<std::int16_t>::min(), std::int16_t{-1},
                               std::int16_t{0}, std::numeric_limits<std::int16_t>::max()}) {
      values.push_back({0x21, static_cast<std::uint8_t>(bits * 36), level,
                        static_cast<std::uint16_t>(bits * 9000), (bits & 1) != 0, (bits & 2) != 0,
                        (bits & 4) != 0});
    }
  }
  for (const ReceiverLevel& v : values) {
    const CanFrame f = encode(v);
    EXPECT_EQ(f.id, 0x1A1u);
    EXPECT_EQ(f.len, 6);
    EXPECT_EQ(f.data[4], receiver_status_bits(v));
    ReceiverLevel out;
    ASSERT_EQ(decode(f, out), DecodeResult{});
    EXPECT_EQ(out, v);
  }
}

TEST(ReceiverLevel, ReservedStatusBitsAreABadValueAtByte4) {
  for (std::uint8_t status : std::initializer_list<std::uint8_t>{0x08, 0x10, 0x80, 0xFF}) {
    ReceiverLevel r;
    EXPECT_EQ(decode(make_frame(0x1A1, {0, 0, 0, 0, status, 0}), r),
              (DecodeResult{DecodeStatus::kBadValue, 4}))
        << int(status);
  }
}

TEST(ReceiverLevel, WrongLengthsNameTheMessage) {
  for (std::uint8_t len : std::initializer_list<std::uint8_t>{0, 4, 5, 7, 8}) {
    CanFrame f = make_frame(0x1A1, {1, 2, 3, 4, 0, 6, 7, 8});
    f.len = len;
    ReceiverLevel r;
    EXPECT_EQ(decode(f, r), DecodeResult{DecodeStatus::kWrongLength}) << int(len);
    const std::string text = describe(f, kDefaultNodeMap);
    EXPECT_EQ(text.rfind("RCV_LEVEL wrong_length: " + std::to_string(len) + " bytes", 0), 0u)
        << text;
  }
}

TEST(ReceiverLevel, TheReceiversNodeFollowsTheMap) {
  NodeMap nodes;
  nodes.receiver_node = 0x40;
  const CanFrame f = encode(ReceiverLevel{.node = 0x40, .counter = 3, .level_centi_dbm = -1});
  EXPECT_EQ(f.id, 0x1C0u);
  EXPECT_EQ(describe(f, nodes),
            "RCV_LEVEL level=-0.01 dBm cn0=0.00 dB-Hz locked=0 level_valid=0 interference=0 "
            "counter=3");
  EXPECT_FALSE(decode_any(f, kDefaultNodeMap).known);  // 0x40 is no one's in the default map
  EXPECT_EQ(describe(make_frame(0x740, {0x05}), nodes), "RCV_HEARTBEAT state=operational");
  EXPECT_EQ(message_name(FrameType::kEmergency, 0x40, nodes), "RCV_EMCY");
}

TEST(ReceiverNodeMap, FindNodeAndValidate) {
  EXPECT_EQ(find_node(kDefaultNodeMap, 0x21).role, NodeRole::kReceiver);
  EXPECT_EQ(find_node(kDefaultNodeMap, 0x21).leg, 0);
  EXPECT_EQ(node_name(kDefaultNodeMap, 0x21), "RCV");
  EXPECT_EQ(validate(kDefaultNodeMap), "");
  NodeMap clash;
  clash.receiver_node = 0x12;
  EXPECT_EQ(validate(clash), "receiver_node: node id 0x12 is also encoder_nodes[1]");
  clash.receiver_node = 0;
  EXPECT_EQ(validate(clash), "receiver_node: node id 0 is outside 1..127");
  // A drive or encoder on the receiver's id is still that drive or encoder.
  NodeMap overlap;
  overlap.encoder_nodes = {0x21, 0x22, 0x23};
  EXPECT_EQ(find_node(overlap, 0x21).role, NodeRole::kEncoder);
  EXPECT_EQ(validate(overlap), "receiver_node: node id 0x21 is also encoder_nodes[0]");
}

}  // namespace
}  // namespace zenith::can
