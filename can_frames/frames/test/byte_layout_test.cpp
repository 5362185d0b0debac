// Little-endian byte layouts against frames written out by hand from CiA 301, 402 and 406.
// Each case encodes a value, compares with the hand-written frame, and decodes the frame back.
#include <gtest/gtest.h>

#include <string>

#include "can_frames/frames/test/frame_examples.hpp"

namespace zenith::can {
namespace {

using testing::make_frame;

struct LayoutCase {
  std::string name;
  FrameValue value;
  CanFrame bytes;
};

std::string hex(const CanFrame& f) {
  std::string s = "id " + std::to_string(f.id) + " len " + std::to_string(f.len) + ":";
  for (int i = 0; i < 8; ++i) s += " " + std::to_string(f.data[i]);
  return s;
}

const LayoutCase kCases[] = {
    {"nmt_start_all", NmtFrame{NmtCommand::kStart, 0}, make_frame(0x000, {0x01, 0x00})},
    {"nmt_stop_node_2", NmtFrame{NmtCommand::kStop, 2}, make_frame(0x000, {0x02, 0x02})},
    {"nmt_pre_operational_127", NmtFrame{NmtCommand::kEnterPreOperational, 127},
     make_frame(0x000, {0x80, 0x7F})},
    {"nmt_reset_node_3", NmtFrame{NmtCommand::kResetNode, 3}, make_frame(0x000, {0x81, 0x03})},
    {"nmt_reset_communication_all", NmtFrame{NmtCommand::kResetCommunication, 0},
     make_frame(0x000, {0x82, 0x00})},
    {"sync_without_counter", Sync{0}, make_frame(0x080, {})},
    {"sync_counter_1", Sync{1}, make_frame(0x080, {0x01})},
    {"sync_counter_240", Sync{240}, make_frame(0x080, {0xF0})},
    {"bootup_encoder_1", Heartbeat{0x11, NmtState::kBootUp}, make_frame(0x711, {0x00})},
    {"heartbeat_stopped", Heartbeat{1, NmtState::kStopped}, make_frame(0x701, {0x04})},
    {"heartbeat_operational", Heartbeat{2, NmtState::kOperational}, make_frame(0x702, {0x05})},
    {"heartbeat_pre_operational", Heartbeat{127, NmtState::kPreOperational},
     make_frame(0x77F, {0x7F})},
    {"emcy_following_error", Emergency{1, 0x8611, 0x20, {1, 2, 3, 4, 5}},
     make_frame(0x081, {0x11, 0x86, 0x20, 0x01, 0x02, 0x03, 0x04, 0x05})},
    {"emcy_error_reset", Emergency{0x13, 0x0000, 0x00, {}},
     make_frame(0x093, {0, 0, 0, 0, 0, 0, 0, 0})},
    // SDO: command byte, index low, index high, sub-index, 4 data bytes.
    {"sdo_upload_request_statusword", SdoUploadRequest{5, 0x6041, 0},
     make_frame(0x605, {0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0})},
    {"sdo_download_4_bytes", SdoDownloadRequest{1, 0x6065, 0, 4, 0x00001000},
     make_frame(0x601, {0x23, 0x65, 0x60, 0x00, 0x00, 0x10, 0x00, 0x00})},
    {"sdo_download_3_bytes", SdoDownloadRequest{1, 0x2000, 1, 3, 0x00ABCDEF},
     make_frame(0x601, {0x27, 0x00, 0x20, 0x01, 0xEF, 0xCD, 0xAB, 0x00})},
    {"sdo_download_2_bytes_heartbeat_time", SdoDownloadRequest{0x12, 0x1017, 0, 2, 1000},
     make_frame(0x612, {0x2B, 0x17, 0x10, 0x00, 0xE8, 0x03, 0x00, 0x00})},
    {"sdo_download_1_byte_csp_mode", SdoDownloadRequest{2, 0x6060, 0, 1, 8},
     make_frame(0x602, {0x2F, 0x60, 0x60, 0x00, 0x08, 0x00, 0x00, 0x00})},
    {"sdo_download_size_not_indicated", SdoDownloadRequest{2, 0x6200, 0, 0, 10},
     make_frame(0x602, {0x22, 0x00, 0x62, 0x00, 0x0A, 0x00, 0x00, 0x00})},
    {"sdo_download_response", SdoDownloadResponse{2, 0x6060, 0},
     make_frame(0x582, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0})},
    {"sdo_upload_response_2_bytes", SdoUploadResponse{5, 0x6041, 0, 2, 0x0237},
     make_frame(0x585, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0x00, 0x00})},
    {"sdo_upload_response_4_bytes_resolution", SdoUploadResponse{0x11, 0x6001, 0, 4, 65536},
     make_frame(0x591, {0x43, 0x01, 0x60, 0x00, 0x00, 0x00, 0x01, 0x00})},
    {"sdo_upload_response_1_byte", SdoUploadResponse{1, 0x1001, 0, 1, 0x81},
     make_frame(0x581, {0x4F, 0x01, 0x10, 0x00, 0x81, 0x00, 0x00, 0x00})},
    {"sdo_server_abort_no_object",
     SdoAbort{1, SdoChannel::kServerToClient, 0x1234, 1,
              static_cast<std::uint32_t>(SdoAbortCode::kObjectDoesNotExist)},
     make_frame(0x581, {0x80, 0x34, 0x12, 0x01, 0x00, 0x00, 0x02, 0x06})},
    {"sdo_client_abort_timeout",
     SdoAbort{3, SdoChannel::kClientToServer, 0x6060, 0,
              static_cast<std::uint32_t>(SdoAbortCode::kTimeout)},
     make_frame(0x603, {0x80, 0x60, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05})},
    // PDOs.
    {"encoder_position", EncoderPosition{0x11, 12345}, make_frame(0x191, {0x39, 0x30, 0, 0})},
    {"encoder_position_max", EncoderPosition{0x13, 0xFFFFFFFF},
     make_frame(0x193, {0xFF, 0xFF, 0xFF, 0xFF})},
    {"drive_command_enable", DriveCommand{2, 0x000F, 0x12345678},
     make_frame(0x202, {0x0F, 0x00, 0x78, 0x56, 0x34, 0x12})},
    {"drive_command_negative", DriveCommand{3, 0x0080, -1},
     make_frame(0x203, {0x80, 0x00, 0xFF, 0xFF, 0xFF, 0xFF})},
    {"drive_status", DriveStatus{1, 0x0237, 0x00100000},
     make_frame(0x181, {0x37, 0x02, 0x00, 0x00, 0x10, 0x00})},
    {"drive_status_min", DriveStatus{1, 0xFFFF, INT32_MIN},
     make_frame(0x181, {0xFF, 0xFF, 0x00, 0x00, 0x00, 0x80})},
    {"drive_velocity", DriveVelocity{2, -2, 0x01020304},
     make_frame(0x282, {0xFE, 0xFF, 0xFF, 0xFF, 0x04, 0x03, 0x02, 0x01})},
    // -85.23 dBm, 45.67 dB-Hz, locked and valid, measurement 17.
    {"receiver_level", ReceiverLevel{0x21, 17, -8523, 4567, true, true, false},
     make_frame(0x1A1, {0xB5, 0xDE, 0xD7, 0x11, 0x03, 0x11})},
    {"receiver_level_extremes", ReceiverLevel{0x21, 255, INT16_MIN, 0xFFFF, false, false, true},
     make_frame(0x1A1, {0x00, 0x80, 0xFF, 0xFF, 0x04, 0xFF})},
};

void PrintTo(const LayoutCase& c, std::ostream* os) { *os << c.name; }

class ByteLayout : public ::testing::TestWithParam<LayoutCase> {};

TEST_P(ByteLayout, EncodesToTheHandWrittenBytes) {
  const LayoutCase& c = GetParam();
  const CanFrame encoded = encode_any(c.value);
  EXPECT_EQ(encoded, c.bytes) << "encoded " << hex(encoded) << "\nexpected " << hex(c.bytes);
}

TEST_P(ByteLayout, HandWrittenBytesDecodeToTheValue) {
  const LayoutCase& c = GetParam();
  const AnyFrame any = decode_any(c.bytes, kDefaultNodeMap);
  ASSERT_TRUE(any.known);
  ASSERT_EQ(any.result, DecodeResult{}) << to_string(any.result.status);
  EXPECT_EQ(any.value, c.value);
}

INSTANTIATE_TEST_SUITE_P(CiA, ByteLayout, ::testing::ValuesIn(kCases),
                         [](const auto& p) { return p.param.name; });

}  // namespace
}  // namespace zenith::can
