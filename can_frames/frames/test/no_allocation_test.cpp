// Encoding and decoding run in the 10 ms loop: no heap allocation, for every frame type and
// for decode_any on frames of every kind (valid, malformed, unknown).
#include <gtest/gtest.h>

#include "can_frames/frames/test/frame_examples.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::can {
namespace {

TEST(NoAllocation, EncodeDecodeAndDecodeAny) {
  std::vector<CanFrame> frames;
  for (FrameType type : testing::kAllFrameTypes) {
    const CanFrame f = testing::base_frame(type);
    frames.push_back(f);
    CanFrame shorter = f;
    shorter.len = static_cast<std::uint8_t>(f.len > 0 ? f.len - 1 : 2);
    frames.push_back(shorter);
  }
  frames.push_back(testing::make_frame(0x123, {1, 2, 3}));
  int ok = 0;
  const long before = zenith::testing::allocation_count();
  for (int round = 0; round < 10; ++round) {
    for (const CanFrame& f : frames) {
      const AnyFrame any = decode_any(f, kDefaultNodeMap);
      ok += any.result.ok() && any.known;
      for (FrameType type : testing::kAllFrameTypes) ok += testing::decode_as(type, f).ok();
      if (any.known && any.result.ok()) ok += encode_any(any.value) == f;
    }
    ok += encode(NmtFrame{}).len + encode(Sync{3}).len + encode(Heartbeat{}).len +
          encode(Emergency{}).len + encode(SdoDownloadRequest{}).len +
          encode(SdoUploadRequest{}).len + encode(SdoUploadResponse{}).len +
          encode(SdoDownloadResponse{}).len + encode(SdoAbort{}).len +
          encode(EncoderPosition{}).len + encode(DriveCommand{}).len + encode(DriveStatus{}).len +
          encode(DriveVelocity{}).len;
  }
  EXPECT_EQ(zenith::testing::allocation_count(), before);
  EXPECT_GT(ok, 0);
  auto* probe = new int(1);  // the counter itself works
  EXPECT_GT(zenith::testing::allocation_count(), before);
  delete probe;
}

}  // namespace
}  // namespace zenith::can
