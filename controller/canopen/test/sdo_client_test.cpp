// SdoClientChannel against scripted server answers: the frames it sends, what it accepts, its
// timeout, retries and client aborts.
#include <gtest/gtest.h>

#include "can_frames/frames/sdo.hpp"
#include "controller/canopen/sdo_client.hpp"

namespace zenith::ctl::canopen {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::uint8_t kNode = 0x12;

can::TimedFrame at(const can::CanFrame& f, std::int64_t t) { return can::TimedFrame{f, t}; }

can::CanFrame upload_response(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                              std::uint8_t size) {
  return can::encode(can::SdoUploadResponse{kNode, index, sub, size, value});
}

can::CanFrame server_abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
  can::SdoAbort a;
  a.node = kNode;
  a.channel = can::SdoChannel::kServerToClient;
  a.index = index;
  a.subindex = sub;
  a.code = code;
  return can::encode(a);
}

struct Fixture : ::testing::Test {
  SdoClientChannel sdo{kNode, SdoTiming{100 * kMs, 2}};
  ArrayFrameOutput<16> out;
  SdoResult result;
};

using SdoClient = Fixture;

TEST_F(SdoClient, WriteSendsAnExpeditedDownloadAndTakesTheConfirmation) {
  ASSERT_TRUE(sdo.start(SdoRequest{SdoAccess::kWrite, 0x6200, 0, 2, 10}, 0, out));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 0x612u);
  EXPECT_EQ(out[0].len, 8);
  EXPECT_EQ(out[0].data[0], 0x2B);  // 2 bytes
  EXPECT_EQ(out[0].data[1], 0x00);
  EXPECT_EQ(out[0].data[2], 0x62);
  EXPECT_EQ(out[0].data[4], 10);
  EXPECT_TRUE(sdo.busy());
  EXPECT_FALSE(sdo.start(SdoRequest{}, 0, out)) << "one transfer at a time";
  EXPECT_TRUE(
      sdo.on_response(at(can::encode(can::SdoDownloadResponse{kNode, 0x6200, 0}), kMs), out));
  ASSERT_TRUE(sdo.take_result(result));
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(result.attempts, 1);
  EXPECT_EQ(result.t_ns, kMs);
  EXPECT_FALSE(sdo.take_result(result)) << "handed out once";
}

TEST_F(SdoClient, ReadChecksTheIndicatedSize) {
  ASSERT_TRUE(sdo.start(SdoRequest{SdoAccess::kRead, 0x6001, 0, 4, 0}, 0, out));
  EXPECT_EQ(out[0].data[0], 0x40);
  ASSERT_TRUE(sdo.on_response(at(upload_response(0x6001, 0, 65536, 4), kMs), out));
  ASSERT_TRUE(sdo.take_result(result));
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(result.value, 65536u);

  ASSERT_TRUE(sdo.start(SdoRequest{SdoAccess::kRead, 0x1017, 0, 2, 0}, 0, out));
  ASSERT_TRUE(sdo.on_response(at(upload_response(0x1017, 0, 100, 4), kMs), out));
  ASSERT_TRUE(sdo.take_result(result));
  EXPECT_EQ(result.outcome, SdoOutcome::kWrongSize);
  EXPECT_EQ(result.size_bytes, 4);
}

TEST_F(SdoClient, SizeNotIndicatedIsCutToTheObjectSize) {
  ASSERT_TRUE(sdo.start(SdoRequest{SdoAccess::kRead, 0x6061, 0, 1, 0}, 0, out));
  ASSERT_TRUE(sdo.on_response(at(upload_response(0x6061, 0, 0xABCDEF08, 0), kMs), out));
  ASSERT_TRUE(sdo.take_result(result));
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(result.value, 0x08u);
}

TEST_F(SdoClient, ServerAbortEndsTheTransferWithItsCode) {
  ASSERT_TRUE(sdo.start(SdoRequest{SdoAccess::kWrite, 0x1800, 2, 1, 253}, 0, out));
  ASSERT_TRUE(sdo.on_response(at(server_abort(0x1800, 2, 0x06090030), kMs), out));
  ASSERT_TRUE(sdo.take_result(result));
  EXPECT_EQ(result.outcome, SdoOutcome::kAborted);
  EXPECT_EQ(result.abort_code, 0x06090030u);
  EXPECT_EQ(sdo_abort_name(result.abort_code), "invalid_value");
  EXPECT_EQ(sdo_abort_text(result.abort_code), "Invalid value for parameter (download only)");
  EXPECT_EQ(sdo_abort_name(0x12345678), "unknown_abort_code");
  EXPECT_EQ(sdo_abort_text(0x12345678), "not a CiA 301 abort code");
}

TEST_F(SdoClient, AnswersForAnotherObjectAreStrayAndIgnored) {
  ASSERT_TRUE(sdo.start(SdoRequest{SdoAccess::kRead, 0x6001, 0, 4, 0}, 0, out));
  EXPECT_FALSE(sdo.on_response(at(upload_response(0x1000, 0, 0x196, 4), kMs), out));
  EXPECT_FALSE(sdo.on_response(at(server_abort(0x6002, 0, 0x06020000), kMs), out));
  EXPECT_EQ(sdo.stray_responses(), 2u);
  EXPECT_TRUE(sdo.busy());
  // A refusal of the request as a whole (object 0000:00) does end it.
  EXPECT_TRUE(sdo.on_response(at(server_abort(0, 0, 0x05040001), kMs), out));
  ASSERT_TRUE(sdo.take_result(result));
  EXPECT_EQ(result.outcome, SdoOutcome::kAborted);
  // Nothing open: any answer is stray.
  EXPECT_FALSE(sdo.on_response(at(upload_response(0x6001, 0, 1, 4), kMs), out));
  EXPECT_EQ(sdo.stray_responses(), 3u);
}

TEST_F(SdoClient, WrongSpecifierIsAProtocolErrorAndIsAbortedByTheClient) {
  ASSERT_TRUE(sdo.start(SdoRequest{SdoAccess::kRead, 0x6001, 0, 4, 0}, 0, out));
  out.clear();
  ASSERT_TRUE(
      sdo.on_response(at(can::encode(can::SdoDownloadResponse{kNode, 0x6001, 0}), kMs), out));
  ASSERT_TRUE(sdo.take_result(result));
  EXPECT_EQ(result.outcome, SdoOutcome::kProtocolError);
  ASSERT_EQ(out.size(), 1u);
  can::SdoAbort a;
  ASSERT_TRUE(can::decode(out[0], a).ok());
  EXPECT_EQ(a.channel, can::SdoChannel::kClientToServer);
  EXPECT_EQ(a.code, 0x05040001u);

  // A segmented upload initiate (e = 0) is refused the same way.
  ASSERT_TRUE(sdo.start(SdoRequest{SdoAccess::kRead, 0x1008, 0, 0, 0}, 0, out));
  can::CanFrame segmented = upload_response(0x1008, 0, 20, 4);
  segmented.data[0] = 0x41;  // scs 2, e = 0, s = 1
  ASSERT_TRUE(sdo.on_response(at(segmented, kMs), out));
  ASSERT_TRUE(sdo.take_result(result));
  EXPECT_EQ(result.outcome, SdoOutcome::kProtocolError);

  // An upload answer to a write.
  ASSERT_TRUE(sdo.start(SdoRequest{SdoAccess::kWrite, 0x6060, 0, 1, 8}, 0, out));
  ASSERT_TRUE(sdo.on_response(at(upload_response(0x6060, 0, 8, 1), kMs), out));
  ASSERT_TRUE(sdo.take_result(result));
  EXPECT_EQ(result.outcome, SdoOutcome::kProtocolError);
}

TEST_F(SdoClient, TimeoutAbortsRetriesThenGivesUp) {
  ASSERT_TRUE(sdo.start(SdoRequest{SdoAccess::kRead, 0x1000, 0, 4, 0}, 0, out));
  out.clear();
  sdo.advance(100 * kMs, out);  // not yet: the timeout must be exceeded
  EXPECT_EQ(out.size(), 0u);
  sdo.advance(100 * kMs + 1, out);
  ASSERT_EQ(out.size(), 2u);
  can::SdoAbort a;
  ASSERT_TRUE(can::decode(out[0], a).ok());
  EXPECT_EQ(a.code, 0x05040000u);  // SDO protocol timed out
  EXPECT_EQ(a.index, 0x1000);
  can::SdoUploadRequest again;
  ASSERT_TRUE(can::decode(out[1], again).ok());
  EXPECT_EQ(again.index, 0x1000);
  sdo.advance(200 * kMs + 2, out);
  EXPECT_FALSE(sdo.take_result(result));
  sdo.advance(300 * kMs + 3, out);
  ASSERT_TRUE(sdo.take_result(result));
  EXPECT_EQ(result.outcome, SdoOutcome::kTimeout);
  EXPECT_EQ(result.attempts, 3);
  EXPECT_EQ(sdo.timeouts(), 3u);
  EXPECT_FALSE(sdo.busy());
}

TEST_F(SdoClient, ALateAnswerToARetriedRequestIsTaken) {
  ASSERT_TRUE(sdo.start(SdoRequest{SdoAccess::kRead, 0x1000, 0, 4, 0}, 0, out));
  sdo.advance(101 * kMs, out);
  ASSERT_TRUE(sdo.on_response(at(upload_response(0x1000, 0, 0x20192, 4), 150 * kMs), out));
  ASSERT_TRUE(sdo.take_result(result));
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(result.attempts, 2);
}

TEST_F(SdoClient, MalformedFramesAreCountedAndTheTransferWaits) {
  ASSERT_TRUE(sdo.start(SdoRequest{SdoAccess::kRead, 0x1000, 0, 4, 0}, 0, out));
  can::CanFrame shorter = upload_response(0x1000, 0, 1, 4);
  shorter.len = 7;
  EXPECT_FALSE(sdo.on_response(at(shorter, kMs), out));
  can::CanFrame remote = upload_response(0x1000, 0, 1, 4);
  remote.flags = can::kFlagRtr;
  EXPECT_FALSE(sdo.on_response(at(remote, kMs), out));
  EXPECT_FALSE(
      sdo.on_response(at(can::encode(can::SdoDownloadResponse{0x13, 0x1000, 0}), kMs), out))
      << "another node's channel";
  EXPECT_EQ(sdo.malformed_responses(), 2u);
  EXPECT_TRUE(sdo.busy());
}

TEST_F(SdoClient, MalformedRequestsAreRefused) {
  EXPECT_FALSE(sdo.start(SdoRequest{SdoAccess::kWrite, 0x6040, 0, 0, 0}, 0, out));
  EXPECT_FALSE(sdo.start(SdoRequest{SdoAccess::kWrite, 0x6040, 0, 5, 0}, 0, out));
  EXPECT_FALSE(sdo.start(SdoRequest{SdoAccess::kRead, 0x6040, 0, 5, 0}, 0, out));
  EXPECT_EQ(out.size(), 0u);
}

TEST_F(SdoClient, CancelDropsTheTransferWithoutAResult) {
  ASSERT_TRUE(sdo.start(SdoRequest{SdoAccess::kRead, 0x1000, 0, 4, 0}, 0, out));
  sdo.cancel();
  EXPECT_FALSE(sdo.busy());
  EXPECT_FALSE(sdo.on_response(at(upload_response(0x1000, 0, 1, 4), kMs), out));
  EXPECT_FALSE(sdo.take_result(result));
  EXPECT_EQ(sdo.stray_responses(), 1u);
}

}  // namespace
}  // namespace zenith::ctl::canopen
