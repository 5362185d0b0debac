// SDO server: expedited reads and writes, and every abort class a real node gives.
#include "plant/canopen/sdo_server.hpp"

#include <gtest/gtest.h>

#include "plant/canopen/drive_node.hpp"
#include "plant/canopen/encoder_node.hpp"
#include "plant/canopen/test/scripted_master.hpp"

namespace zenith::plant::canopen {
namespace {

using can::SdoAbortCode;
using testing::is_abort;
using testing::is_download_ok;
using testing::is_upload;
using testing::kMs;
using testing::ScriptedMaster;

struct FixedSource final : EncoderSource {
  std::uint32_t position_counts(std::int64_t) noexcept override { return 0x4321; }
};

class SdoOnNodes : public ::testing::Test {
 protected:
  void SetUp() override {
    encoder_master.power_on(0);
    drive_master.power_on(0);
  }
  FixedSource source;
  EncoderNode encoder{EncoderConfig{}, source};
  DriveNode drive{DriveConfig{}};
  ScriptedMaster encoder_master{encoder};
  ScriptedMaster drive_master{drive};
};

TEST_F(SdoOnNodes, DeviceTypeAndIdentity) {
  EXPECT_TRUE(is_upload(encoder_master.read(0x1000, 0, kMs), 0x00010196, 4));
  EXPECT_TRUE(is_upload(drive_master.read(0x1000, 0, kMs), 0x00020192, 4));
  EXPECT_TRUE(is_upload(encoder_master.read(0x1018, 0, kMs), 4, 1));
  EXPECT_TRUE(is_upload(encoder_master.read(0x1018, 1, kMs), kZenithVendorId, 4));
  EXPECT_TRUE(is_upload(encoder_master.read(0x1018, 2, kMs), 406, 4));
  EXPECT_TRUE(is_upload(drive_master.read(0x1018, 2, kMs), 402, 4));
  EXPECT_TRUE(is_upload(drive_master.read(0x1018, 3, kMs), 0x00010000, 4));
  EXPECT_TRUE(is_upload(drive_master.read(0x1018, 4, kMs), 0, 4));
  EXPECT_TRUE(is_upload(drive_master.read(0x1014, 0, kMs), 0x81, 4));
  EXPECT_TRUE(is_upload(encoder_master.read(0x1005, 0, kMs), 0x80, 4));
}

TEST_F(SdoOnNodes, ResponseEchoesTheMultiplexerAtTheRequestTime) {
  encoder_master.read(0x1018, 1, 7 * kMs + 3);
  ASSERT_EQ(encoder_master.out.size(), 1u);
  EXPECT_EQ(encoder_master.out[0].frame.id, 0x591u);
  EXPECT_EQ(encoder_master.out[0].due_ns, 7 * kMs + 3);
  const testing::SdoReply r = encoder_master.reply();
  EXPECT_EQ(r.index, 0x1018);
  EXPECT_EQ(r.subindex, 1);
}

TEST_F(SdoOnNodes, PdoParametersAreReadable) {
  EXPECT_TRUE(is_upload(encoder_master.read(0x1800, 0, kMs), 5, 1));
  EXPECT_TRUE(is_upload(encoder_master.read(0x1800, 1, kMs), 0x40000191, 4));
  EXPECT_TRUE(is_upload(encoder_master.read(0x1800, 2, kMs), 254, 1));
  EXPECT_TRUE(is_upload(encoder_master.read(0x1800, 5, kMs), 10, 2));
  EXPECT_TRUE(is_upload(encoder_master.read(0x1A00, 0, kMs), 1, 1));
  EXPECT_TRUE(is_upload(encoder_master.read(0x1A00, 1, kMs), 0x60040020, 4));
  EXPECT_TRUE(is_upload(drive_master.read(0x1400, 1, kMs), 0x201, 4));
  EXPECT_TRUE(is_upload(drive_master.read(0x1400, 2, kMs), 1, 1));
  EXPECT_TRUE(is_upload(drive_master.read(0x1600, 0, kMs), 2, 1));
  EXPECT_TRUE(is_upload(drive_master.read(0x1600, 1, kMs), 0x60400010, 4));
  EXPECT_TRUE(is_upload(drive_master.read(0x1600, 2, kMs), 0x607A0020, 4));
  EXPECT_TRUE(is_upload(drive_master.read(0x1800, 1, kMs), 0x40000181, 4));
  EXPECT_TRUE(is_upload(drive_master.read(0x1801, 1, kMs), 0x40000281, 4));
  EXPECT_TRUE(is_upload(drive_master.read(0x1A00, 1, kMs), 0x60410010, 4));
  EXPECT_TRUE(is_upload(drive_master.read(0x1A00, 2, kMs), 0x60640020, 4));
  EXPECT_TRUE(is_upload(drive_master.read(0x1A01, 1, kMs), 0x606C0020, 4));
  EXPECT_TRUE(is_upload(drive_master.read(0x1A01, 2, kMs), 0x60F40020, 4));
}

TEST_F(SdoOnNodes, SignedValuesComeBackInTheirSize) {
  EXPECT_TRUE(is_upload(drive_master.read(0x6060, 0, kMs), 8, 1));
  EXPECT_TRUE(is_upload(drive_master.read(0x605A, 0, kMs), 2, 2));
  EXPECT_TRUE(is_upload(drive_master.read(0x60C2, 2, kMs), 0xFD, 1));  // -3: milliseconds
  EXPECT_TRUE(is_upload(drive_master.read(0x6502, 0, kMs), 0x80, 4));
}

TEST_F(SdoOnNodes, ObjectAndSubindexThatDoNotExist) {
  EXPECT_TRUE(is_abort(encoder_master.read(0x2000, 0, kMs), SdoAbortCode::kObjectDoesNotExist));
  EXPECT_TRUE(
      is_abort(encoder_master.write(0x2000, 0, 1, 1, kMs), SdoAbortCode::kObjectDoesNotExist));
  EXPECT_TRUE(is_abort(encoder_master.read(0x1400, 0, kMs), SdoAbortCode::kObjectDoesNotExist));
  EXPECT_TRUE(is_abort(encoder_master.read(0x6040, 0, kMs), SdoAbortCode::kObjectDoesNotExist));
  EXPECT_TRUE(is_abort(drive_master.read(0x6004, 0, kMs), SdoAbortCode::kObjectDoesNotExist));
  EXPECT_TRUE(is_abort(encoder_master.read(0x1018, 5, kMs), SdoAbortCode::kSubindexDoesNotExist));
  EXPECT_TRUE(is_abort(encoder_master.read(0x1800, 4, kMs), SdoAbortCode::kSubindexDoesNotExist));
  EXPECT_TRUE(
      is_abort(drive_master.write(0x1400, 3, 0, 2, kMs), SdoAbortCode::kSubindexDoesNotExist));
  EXPECT_TRUE(is_abort(drive_master.read(0x6041, 1, kMs), SdoAbortCode::kSubindexDoesNotExist));
}

TEST_F(SdoOnNodes, ReadOnlyAndConstRefuseWrites) {
  EXPECT_TRUE(is_abort(encoder_master.write(0x1000, 0, 0, 4, kMs), SdoAbortCode::kWriteOfReadOnly));
  EXPECT_TRUE(is_abort(encoder_master.write(0x1001, 0, 0, 1, kMs), SdoAbortCode::kWriteOfReadOnly));
  EXPECT_TRUE(is_abort(encoder_master.write(0x1018, 1, 7, 4, kMs), SdoAbortCode::kWriteOfReadOnly));
  EXPECT_TRUE(is_abort(encoder_master.write(0x6004, 0, 7, 4, kMs), SdoAbortCode::kWriteOfReadOnly));
  EXPECT_TRUE(is_abort(drive_master.write(0x6041, 0, 7, 2, kMs), SdoAbortCode::kWriteOfReadOnly));
  EXPECT_TRUE(is_abort(drive_master.write(0x6064, 0, 7, 4, kMs), SdoAbortCode::kWriteOfReadOnly));
  // Mappings are fixed: both the count and the entries.
  EXPECT_TRUE(is_abort(drive_master.write(0x1A00, 0, 0, 1, kMs), SdoAbortCode::kWriteOfReadOnly));
  EXPECT_TRUE(
      is_abort(drive_master.write(0x1600, 1, 0x60400010, 4, kMs), SdoAbortCode::kWriteOfReadOnly));
  EXPECT_TRUE(is_abort(encoder_master.write(0x1A00, 1, 0x60040020, 4, kMs),
                       SdoAbortCode::kWriteOfReadOnly));
  EXPECT_TRUE(is_abort(encoder_master.write(0x1800, 0, 5, 1, kMs), SdoAbortCode::kWriteOfReadOnly));
  EXPECT_TRUE(is_upload(drive_master.read(0x1A00, 0, kMs), 2, 1));  // unchanged
}

TEST_F(SdoOnNodes, SizeMustMatchTheObject) {
  EXPECT_TRUE(
      is_abort(encoder_master.write(0x1017, 0, 100, 4, kMs), SdoAbortCode::kLengthMismatch));
  EXPECT_TRUE(
      is_abort(encoder_master.write(0x1017, 0, 100, 1, kMs), SdoAbortCode::kLengthMismatch));
  EXPECT_TRUE(is_abort(drive_master.write(0x607A, 0, 100, 2, kMs), SdoAbortCode::kLengthMismatch));
  EXPECT_TRUE(is_upload(encoder_master.read(0x1017, 0, kMs), 0, 2));
  // Size not indicated (command 0x22): the object's own size is taken.
  EXPECT_TRUE(is_download_ok(encoder_master.write(0x1017, 0, 0xAB0064, 0, 2 * kMs)));
  EXPECT_TRUE(is_upload(encoder_master.read(0x1017, 0, 2 * kMs), 100, 2));
}

TEST_F(SdoOnNodes, RangesGiveTooHighAndTooLow) {
  EXPECT_TRUE(is_abort(drive_master.write(0x605A, 0, 9, 2, kMs), SdoAbortCode::kValueTooHigh));
  EXPECT_TRUE(is_abort(drive_master.write(0x605A, 0, 0xFFFF, 2, kMs), SdoAbortCode::kValueTooLow));
  EXPECT_TRUE(is_abort(drive_master.write(0x605E, 0, 3, 2, kMs), SdoAbortCode::kValueTooHigh));
  EXPECT_TRUE(is_abort(drive_master.write(0x6007, 0, 4, 2, kMs), SdoAbortCode::kValueTooHigh));
  EXPECT_TRUE(is_abort(encoder_master.write(0x6001, 0, 0, 4, kMs), SdoAbortCode::kValueTooLow));
  EXPECT_TRUE(
      is_abort(encoder_master.write(0x6001, 0, 65537, 4, kMs), SdoAbortCode::kValueTooHigh));
  EXPECT_TRUE(
      is_abort(encoder_master.write(0x6002, 0, 70000, 4, kMs), SdoAbortCode::kValueTooHigh));
  EXPECT_TRUE(is_download_ok(drive_master.write(0x605A, 0, 6, 2, kMs)));
  EXPECT_TRUE(is_upload(drive_master.read(0x605A, 0, kMs), 6, 2));
}

TEST_F(SdoOnNodes, InvalidValuesGiveValueRangeExceeded) {
  EXPECT_TRUE(is_abort(drive_master.write(0x6060, 0, 6, 1, kMs), SdoAbortCode::kInvalidValue));
  EXPECT_TRUE(is_abort(drive_master.write(0x6060, 0, 0, 1, kMs), SdoAbortCode::kInvalidValue));
  EXPECT_TRUE(is_download_ok(drive_master.write(0x6060, 0, 8, 1, kMs)));
  EXPECT_TRUE(is_abort(encoder_master.write(0x1800, 2, 0, 1, kMs), SdoAbortCode::kInvalidValue));
  EXPECT_TRUE(is_abort(encoder_master.write(0x1800, 2, 252, 1, kMs), SdoAbortCode::kInvalidValue));
  EXPECT_TRUE(is_abort(drive_master.write(0x1800, 2, 254, 1, kMs), SdoAbortCode::kInvalidValue));
  EXPECT_TRUE(is_abort(drive_master.write(0x1400, 2, 250, 1, kMs), SdoAbortCode::kInvalidValue));
  EXPECT_TRUE(is_abort(encoder_master.write(0x1800, 1, 0x40000192, 4, kMs),
                       SdoAbortCode::kInvalidValue));  // another identifier
  EXPECT_TRUE(is_abort(encoder_master.write(0x1005, 0, 0x81, 4, kMs), SdoAbortCode::kInvalidValue));
  EXPECT_TRUE(is_download_ok(encoder_master.write(0x1005, 0, 0x80, 4, kMs)));
}

TEST_F(SdoOnNodes, CobIdValidBitIsWritableAndRtrBitStays) {
  EXPECT_TRUE(is_download_ok(encoder_master.write(0x1800, 1, 0x80000191, 4, kMs)));
  EXPECT_TRUE(is_upload(encoder_master.read(0x1800, 1, kMs), 0xC0000191, 4));
  EXPECT_TRUE(is_download_ok(encoder_master.write(0x1800, 1, 0x191, 4, kMs)));
  EXPECT_TRUE(is_upload(encoder_master.read(0x1800, 1, kMs), 0x40000191, 4));
}

TEST_F(SdoOnNodes, UnsupportedProtocolsAbortWithTheRightCode) {
  // Download segment and upload segment with no transfer open.
  EXPECT_TRUE(is_abort(encoder_master.raw_sdo({0x00, 1, 2, 3, 4, 5, 6, 7}, kMs),
                       SdoAbortCode::kCommandSpecifierInvalid));
  EXPECT_TRUE(is_abort(encoder_master.raw_sdo({0x60, 0, 0, 0, 0, 0, 0, 0}, kMs),
                       SdoAbortCode::kCommandSpecifierInvalid));
  // Block download and block upload initiate, and the undefined specifier 7.
  EXPECT_TRUE(is_abort(encoder_master.raw_sdo({0xC6, 0x18, 0x10, 1, 4, 0, 0, 0}, kMs),
                       SdoAbortCode::kCommandSpecifierInvalid));
  const testing::SdoReply block_up =
      encoder_master.raw_sdo({0xA4, 0x18, 0x10, 1, 0x7F, 0, 0, 0}, kMs);
  EXPECT_TRUE(is_abort(block_up, SdoAbortCode::kCommandSpecifierInvalid));
  EXPECT_EQ(block_up.index, 0x1018);
  EXPECT_TRUE(is_abort(encoder_master.raw_sdo({0xE0, 0, 0, 0, 0, 0, 0, 0}, kMs),
                       SdoAbortCode::kCommandSpecifierInvalid));
  // Segmented download initiate: size mismatch, then segmented transfer unsupported.
  EXPECT_TRUE(is_abort(encoder_master.raw_sdo({0x21, 0x17, 0x10, 0, 8, 0, 0, 0}, kMs),
                       SdoAbortCode::kLengthMismatch));
  EXPECT_TRUE(is_abort(encoder_master.raw_sdo({0x21, 0x17, 0x10, 0, 2, 0, 0, 0}, kMs),
                       SdoAbortCode::kUnsupportedAccess));
  EXPECT_TRUE(is_abort(encoder_master.raw_sdo({0x21, 0x00, 0x10, 0, 4, 0, 0, 0}, kMs),
                       SdoAbortCode::kWriteOfReadOnly));
}

TEST_F(SdoOnNodes, ClientAbortsShortFramesAndOtherNodesGetNoAnswer) {
  encoder_master.raw_sdo({0x80, 0x17, 0x10, 0, 0, 0, 0x04, 0x05}, kMs);
  EXPECT_TRUE(encoder_master.out.empty());
  encoder_master.send(testing::make_frame(0x611, {0x40, 0x00, 0x10, 0x00}), kMs);
  EXPECT_TRUE(encoder_master.out.empty());
  encoder_master.send(can::encode(can::SdoUploadRequest{0x12, 0x1000, 0}), kMs);
  EXPECT_TRUE(encoder_master.out.empty());
  can::CanFrame rtr = can::encode(can::SdoUploadRequest{0x11, 0x1000, 0});
  rtr.flags = can::kFlagRtr;
  encoder_master.send(rtr, kMs);
  EXPECT_TRUE(encoder_master.out.empty());
  can::CanFrame invalid = can::encode(can::SdoUploadRequest{0x11, 0x1000, 0});
  invalid.len = 9;  // not a CAN frame
  encoder_master.send(invalid, kMs);
  EXPECT_TRUE(encoder_master.out.empty());
  encoder_master.read(0x1000, 0, kMs);
  EXPECT_EQ(encoder_master.out.size(), 1u);  // the same request, well formed
}

TEST_F(SdoOnNodes, WorksInOperational) {
  encoder_master.start(kMs);
  EXPECT_TRUE(is_upload(encoder_master.read(0x6001, 0, 2 * kMs), 65536, 4));
  EXPECT_TRUE(is_upload(encoder_master.read(0x6004, 0, 2 * kMs), 0x4321, 4));
  EXPECT_TRUE(is_download_ok(encoder_master.write(0x6200, 0, 20, 2, 3 * kMs)));
}

// Write-only objects exist in CiA 301 but not in these nodes: the server alone, on a dictionary.
struct AcceptAll final : ObjectAccess {
  std::uint32_t check_write(const ObjectEntry&, std::uint32_t) noexcept override {
    return kSdoAccept;
  }
  void after_write(const ObjectEntry&, std::int64_t, FrameSink&) noexcept override { ++writes; }
  void before_read(ObjectEntry&, std::int64_t) noexcept override { ++reads; }
  int writes = 0;
  int reads = 0;
};

TEST(SdoServer, WriteOnlyRefusesReads) {
  ObjectDictionary od;
  od.add(0x2000, 0, DataType::kUnsigned32, Access::kWriteOnly, 0, "command");
  AcceptAll access;
  testing::Sink out;
  const can::CanFrame read = can::encode(can::SdoUploadRequest{0x09, 0x2000, 0});
  EXPECT_EQ(serve_sdo_request({read, 0}, 0x09, od, access, out), SdoOutcome::kAborted);
  can::SdoAbort abort;
  ASSERT_TRUE(can::decode(out[0].frame, abort).ok());
  EXPECT_EQ(abort.code, testing::abort_code(SdoAbortCode::kReadOfWriteOnly));
  EXPECT_EQ(access.reads, 0);
  const can::CanFrame write = can::encode(can::SdoDownloadRequest{0x09, 0x2000, 0, 4, 0xCAFE});
  EXPECT_EQ(serve_sdo_request({write, 0}, 0x09, od, access, out), SdoOutcome::kDownloaded);
  EXPECT_EQ(od.find_entry(0x2000, 0)->value, 0xCAFEu);
  EXPECT_EQ(access.writes, 1);
}

TEST(SdoServer, NodeChecksRunAfterTheGenericOnes) {
  struct RefuseAll final : ObjectAccess {
    std::uint32_t check_write(const ObjectEntry&, std::uint32_t) noexcept override {
      ++checks;
      return 0x08000022;
    }
    void after_write(const ObjectEntry&, std::int64_t, FrameSink&) noexcept override {}
    void before_read(ObjectEntry&, std::int64_t) noexcept override {}
    int checks = 0;
  } access;
  ObjectDictionary od;
  od.add(0x2000, 0, DataType::kInteger8, Access::kReadWrite, 0, ObjectDictionary::Range{-5, 5},
         "x");
  testing::Sink out;
  const can::CanFrame too_low = can::encode(can::SdoDownloadRequest{0x09, 0x2000, 0, 1, 0xF0});
  serve_sdo_request({too_low, 0}, 0x09, od, access, out);
  EXPECT_EQ(access.checks, 0);
  const can::CanFrame ok = can::encode(can::SdoDownloadRequest{0x09, 0x2000, 0, 1, 0xFB});
  out.clear();
  EXPECT_EQ(serve_sdo_request({ok, 0}, 0x09, od, access, out), SdoOutcome::kAborted);
  EXPECT_EQ(access.checks, 1);
  can::SdoAbort abort;
  ASSERT_TRUE(can::decode(out[0].frame, abort).ok());
  EXPECT_EQ(abort.code, 0x08000022u);
  EXPECT_EQ(od.find_entry(0x2000, 0)->value, 0u);
}

}  // namespace
}  // namespace zenith::plant::canopen
