// decode_any: classification by function code, node role and SDO specifier; unknown frames
// are unknown, not errors; decoding failures are reported with the type.
#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "can_frames/frames/test/frame_examples.hpp"

namespace zenith::can {
namespace {

using testing::make_frame;

struct ClassifyCase {
  std::string name;
  CanFrame frame;
  std::optional<FrameType> type;  ///< nullopt: unknown
  std::uint8_t node;
  DecodeResult result;
};

const ClassifyCase kCases[] = {
    {"nmt", make_frame(0x000, {0x01, 0x00}), FrameType::kNmt, 0, {}},
    {"sync", make_frame(0x080, {}), FrameType::kSync, 0, {}},
    {"emcy_node_1", make_frame(0x081, {0, 0, 0, 0, 0, 0, 0, 0}), FrameType::kEmergency, 1, {}},
    {"emcy_node_127", make_frame(0x0FF, {0, 0, 0, 0, 0, 0, 0, 0}), FrameType::kEmergency, 127, {}},
    {"encoder_leg_2", make_frame(0x192, {0, 0, 0, 0}), FrameType::kEncoderPosition, 0x12, {}},
    {"drive_status_leg_3", make_frame(0x183, {0, 0, 0, 0, 0, 0}), FrameType::kDriveStatus, 3, {}},
    {"drive_command_leg_1", make_frame(0x201, {0, 0, 0, 0, 0, 0}), FrameType::kDriveCommand, 1, {}},
    {"drive_velocity_leg_2",
     make_frame(0x282, {0, 0, 0, 0, 0, 0, 0, 0}),
     FrameType::kDriveVelocity,
     2,
     {}},
    {"heartbeat_any_node", make_frame(0x740, {0x05}), FrameType::kHeartbeat, 0x40, {}},
    {"receiver_level",
     make_frame(0x1A1, {0xB5, 0xDE, 0xD7, 0x11, 0x03, 0x11}),
     FrameType::kReceiverLevel,
     0x21,
     {}},
    {"receiver_heartbeat", make_frame(0x721, {0x05}), FrameType::kHeartbeat, 0x21, {}},
    {"receiver_emcy",
     make_frame(0x0A1, {0, 0xFF, 0x81, 0, 0, 0, 0, 0}),
     FrameType::kEmergency,
     0x21,
     {}},
    {"receiver_sdo_upload_response",
     make_frame(0x5A1, {0x4B, 0x10, 0x21, 0, 0x64, 0, 0, 0}),
     FrameType::kSdoUploadResponse,
     0x21,
     {}},
    {"sdo_download_request",
     make_frame(0x611, {0x2F, 0x00, 0x62, 0, 10, 0, 0, 0}),
     FrameType::kSdoDownloadRequest,
     0x11,
     {}},
    {"sdo_upload_request",
     make_frame(0x611, {0x40, 0x01, 0x60, 0, 0, 0, 0, 0}),
     FrameType::kSdoUploadRequest,
     0x11,
     {}},
    {"sdo_client_abort",
     make_frame(0x611, {0x80, 0x01, 0x60, 0, 0, 0, 4, 5}),
     FrameType::kSdoClientAbort,
     0x11,
     {}},
    {"sdo_upload_response",
     make_frame(0x591, {0x43, 0x01, 0x60, 0, 0, 0, 1, 0}),
     FrameType::kSdoUploadResponse,
     0x11,
     {}},
    {"sdo_download_response",
     make_frame(0x591, {0x60, 0x00, 0x62, 0, 0, 0, 0, 0}),
     FrameType::kSdoDownloadResponse,
     0x11,
     {}},
    {"sdo_server_abort",
     make_frame(0x591, {0x80, 0x00, 0x62, 0, 0, 0, 2, 6}),
     FrameType::kSdoServerAbort,
     0x11,
     {}},
    // Known, but not decodable.
    {"encoder_short",
     make_frame(0x191, {0, 0, 0}),
     FrameType::kEncoderPosition,
     0x11,
     {DecodeStatus::kWrongLength}},
    {"heartbeat_rtr",
     make_frame(0x701, {}, kFlagRtr),
     FrameType::kHeartbeat,
     1,
     {DecodeStatus::kUnsupported}},
    {"sdo_segment_request",
     make_frame(0x601, {0x00, 0, 0, 0, 0, 0, 0, 0}),
     FrameType::kSdoDownloadRequest,
     1,
     {DecodeStatus::kUnsupported}},
    {"sdo_block_download",
     make_frame(0x601, {0xC6, 0, 0x20, 0, 0, 0, 0, 0}),
     FrameType::kSdoDownloadRequest,
     1,
     {DecodeStatus::kUnsupported}},
    {"sdo_upload_segment_response",
     make_frame(0x581, {0x00, 1, 2, 3, 4, 5, 6, 7}),
     FrameType::kSdoUploadResponse,
     1,
     {DecodeStatus::kUnsupported}},
    {"sdo_invalid_specifier",
     make_frame(0x581, {0xE0, 0, 0, 0, 0, 0, 0, 0}),
     FrameType::kSdoUploadResponse,
     1,
     {DecodeStatus::kBadValue, 0}},
    {"sdo_empty",
     make_frame(0x601, {}),
     FrameType::kSdoDownloadRequest,
     1,
     {DecodeStatus::kWrongLength}},
    {"sdo_short_abort",
     make_frame(0x581, {0x80, 0, 0}),
     FrameType::kSdoServerAbort,
     1,
     {DecodeStatus::kWrongLength}},
    {"sync_bad_counter", make_frame(0x080, {0}), FrameType::kSync, 0, {DecodeStatus::kBadValue, 0}},
    {"receiver_short",
     make_frame(0x1A1, {0, 0, 0, 0, 0}),
     FrameType::kReceiverLevel,
     0x21,
     {DecodeStatus::kWrongLength}},
    {"receiver_reserved_status_bit",
     make_frame(0x1A1, {0, 0, 0, 0, 0x08, 0}),
     FrameType::kReceiverLevel,
     0x21,
     {DecodeStatus::kBadValue, 4}},
    // Unknown.
    {"time_stamp", make_frame(0x100, {0, 0, 0, 0, 0, 0}), std::nullopt, 0, {}},
    {"nmt_function_with_node", make_frame(0x001, {0x01, 0x00}), std::nullopt, 0, {}},
    {"tpdo1_of_unmapped_node", make_frame(0x184, {0, 0, 0, 0}), std::nullopt, 0, {}},
    {"rpdo1_of_an_encoder", make_frame(0x211, {0, 0, 0, 0, 0, 0}), std::nullopt, 0, {}},
    {"tpdo2_of_an_encoder", make_frame(0x291, {0, 0, 0, 0, 0, 0, 0, 0}), std::nullopt, 0, {}},
    {"rpdo1_of_the_receiver", make_frame(0x221, {0, 0, 0, 0, 0, 0}), std::nullopt, 0, {}},
    {"tpdo2_of_the_receiver", make_frame(0x2A1, {0, 0, 0, 0, 0, 0}), std::nullopt, 0, {}},
    {"tpdo3", make_frame(0x381, {0}), std::nullopt, 0, {}},
    {"sdo_node_0", make_frame(0x600, {0x40, 0, 0, 0, 0, 0, 0, 0}), std::nullopt, 0, {}},
    {"heartbeat_node_0", make_frame(0x700, {0x05}), std::nullopt, 0, {}},
    {"lss", make_frame(0x7E5, {0x04, 0x01}), std::nullopt, 0, {}},
    {"extended", make_frame(0x191, {0, 0, 0, 0}, kFlagExtended), std::nullopt, 0, {}},
    {"error_frame", make_frame(0x004, {0, 0, 0, 0, 0, 0, 0, 0}, kFlagError), std::nullopt, 0, {}},
    {"beyond_11_bits", make_frame(0x891, {0, 0, 0, 0}), std::nullopt, 0, {}},
};

void PrintTo(const ClassifyCase& c, std::ostream* os) { *os << c.name; }

class DecodeAny : public ::testing::TestWithParam<ClassifyCase> {};

TEST_P(DecodeAny, ClassifiesAndDecodes) {
  const ClassifyCase& c = GetParam();
  const AnyFrame any = decode_any(c.frame, kDefaultNodeMap);
  EXPECT_EQ(classify(c.frame, kDefaultNodeMap), c.type);
  ASSERT_EQ(any.known, c.type.has_value());
  if (!any.known) {
    EXPECT_TRUE(std::holds_alternative<std::monostate>(any.value));
    return;
  }
  EXPECT_EQ(any.type, *c.type);
  EXPECT_EQ(any.node, c.node);
  EXPECT_EQ(any.result, c.result) << to_string(any.result.status);
  EXPECT_EQ(std::holds_alternative<std::monostate>(any.value), !c.result.ok());
}

INSTANTIATE_TEST_SUITE_P(Frames, DecodeAny, ::testing::ValuesIn(kCases),
                         [](const auto& p) { return p.param.name; });

TEST(DecodeAnyNodeMap, PdoRolesFollowTheMap) {
  NodeMap nodes;
  nodes.drive_nodes = {0x21, 0x22, 0x23};
  nodes.encoder_nodes = {0x01, 0x02, 0x03};
  nodes.receiver_node = 0x05;
  EXPECT_EQ(classify(make_frame(0x181, {0, 0, 0, 0}), nodes), FrameType::kEncoderPosition);
  EXPECT_EQ(classify(make_frame(0x185, {0, 0, 0, 0, 0, 0}), nodes), FrameType::kReceiverLevel);
  EXPECT_EQ(classify(make_frame(0x1A1, {0, 0, 0, 0, 0, 0}), nodes), FrameType::kDriveStatus);
  EXPECT_EQ(classify(make_frame(0x1A1, {0, 0, 0, 0, 0, 0}), nodes), FrameType::kDriveStatus);
  EXPECT_EQ(classify(make_frame(0x201, {0, 0, 0, 0, 0, 0}), nodes), std::nullopt);
  EXPECT_EQ(classify(make_frame(0x2A3, {0, 0, 0, 0, 0, 0, 0, 0}), nodes),
            FrameType::kDriveVelocity);
  const AnyFrame any = decode_any(make_frame(0x182, {0x10, 0x00, 0x00, 0x00}), nodes);
  ASSERT_TRUE(std::holds_alternative<EncoderPosition>(any.value));
  EXPECT_EQ(std::get<EncoderPosition>(any.value), (EncoderPosition{0x02, 16}));
}

TEST(EncodeAny, InvertsDecodeAny) {
  for (FrameType type : testing::kAllFrameTypes) {
    const FrameValue value = testing::base_value(type);
    const AnyFrame any = decode_any(encode_any(value), kDefaultNodeMap);
    EXPECT_EQ(any.type, type);
    EXPECT_EQ(any.value, value) << frame_spec(type).name;
  }
  EXPECT_EQ(encode_any(std::monostate{}), CanFrame{});
}

}  // namespace
}  // namespace zenith::can
