// Every codec round trips at its boundary values: encode, then decode with the type's own
// decoder, gives the value back.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "can_frames/frames/test/frame_examples.hpp"

namespace zenith::can {
namespace {

template <typename T>
void expect_round_trip(const std::vector<T>& values) {
  for (const T& value : values) {
    const CanFrame frame = encode(value);
    T out{};
    ASSERT_EQ(decode(frame, out), DecodeResult{}) << "frame id " << frame.id;
    EXPECT_EQ(out, value) << "frame id " << frame.id;
  }
}

constexpr std::uint8_t kNodes[] = {1, 2, 0x11, 126, 127};
constexpr std::int32_t kI32Min = std::numeric_limits<std::int32_t>::min();
constexpr std::int32_t kI32Max = std::numeric_limits<std::int32_t>::max();

TEST(RoundTrip, Nmt) {
  std::vector<NmtFrame> values;
  for (NmtCommand c : {NmtCommand::kStart, NmtCommand::kStop, NmtCommand::kEnterPreOperational,
                       NmtCommand::kResetNode, NmtCommand::kResetCommunication}) {
    for (std::uint8_t node : std::initializer_list<std::uint8_t>{0, 1, 64, 127})
      values.push_back({c, node});
  }
  expect_round_trip(values);
}

TEST(RoundTrip, Sync) { expect_round_trip<Sync>({{0}, {1}, {2}, {239}, {240}}); }

TEST(RoundTrip, Heartbeat) {
  std::vector<Heartbeat> values;
  for (NmtState s :
       {NmtState::kBootUp, NmtState::kStopped, NmtState::kOperational, NmtState::kPreOperational}) {
    for (std::uint8_t node : kNodes) values.push_back({node, s});
  }
  expect_round_trip(values);
}

TEST(RoundTrip, Emergency) {
  std::vector<Emergency> values;
  for (std::uint8_t node : kNodes) {
    values.push_back({node, 0x0000, 0x00, {0, 0, 0, 0, 0}});
    values.push_back({node, 0xFFFF, 0xFF, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF}});
    values.push_back({node, 0x8130, 0x11, {0x01, 0x00, 0x00, 0x00, 0x80}});
  }
  expect_round_trip(values);
}

TEST(RoundTrip, SdoExpedited) {
  std::vector<SdoDownloadRequest> downloads;
  std::vector<SdoUploadResponse> uploads;
  for (std::uint8_t node : kNodes) {
    for (std::uint8_t size = 0; size <= 4; ++size) {
      // The largest value that fits the size, and a small one.
      const std::uint32_t max = size == 0 || size == 4 ? 0xFFFFFFFF : (1u << (8 * size)) - 1;
      for (std::uint32_t value : {std::uint32_t{0}, std::uint32_t{1}, max}) {
        downloads.push_back({node, 0x0000, 0x00, size, value});
        downloads.push_back({node, 0xFFFF, 0xFF, size, value});
        uploads.push_back({node, 0x6041, 0x00, size, value});
        uploads.push_back({node, 0xFFFF, 0xFF, size, value});
      }
    }
  }
  expect_round_trip(downloads);
  expect_round_trip(uploads);
}

TEST(RoundTrip, SdoAddressOnly) {
  std::vector<SdoUploadRequest> requests;
  std::vector<SdoDownloadResponse> responses;
  for (std::uint8_t node : kNodes) {
    for (std::uint16_t index : std::initializer_list<std::uint16_t>{0x0000, 0x1000, 0xFFFF}) {
      for (std::uint8_t sub : std::initializer_list<std::uint8_t>{0x00, 0xFF}) {
        requests.push_back({node, index, sub});
        responses.push_back({node, index, sub});
      }
    }
  }
  expect_round_trip(requests);
  expect_round_trip(responses);
}

TEST(RoundTrip, SdoAbortBothChannels) {
  std::vector<SdoAbort> values;
  for (std::uint8_t node : kNodes) {
    for (SdoChannel ch : {SdoChannel::kClientToServer, SdoChannel::kServerToClient}) {
      for (std::uint32_t code : {0u, 0x06020000u, 0xFFFFFFFFu}) {
        values.push_back({node, ch, 0xFFFF, 0xFF, code});
        values.push_back({node, ch, 0x0000, 0x00, code});
      }
    }
  }
  expect_round_trip(values);
}

TEST(RoundTrip, EncoderPosition) {
  std::vector<EncoderPosition> values;
  for (std::uint8_t node : kNodes) {
    for (std::uint32_t counts : {0u, 1u, 65535u, 65536u, 524287u, 0xFFFFFFFFu}) {
      values.push_back({node, counts});
    }
  }
  expect_round_trip(values);
}

TEST(RoundTrip, DrivePdos) {
  std::vector<DriveCommand> commands;
  std::vector<DriveStatus> statuses;
  std::vector<DriveVelocity> velocities;
  for (std::uint8_t node : kNodes) {
    for (std::uint16_t word : std::initializer_list<std::uint16_t>{0x0000, 0x000F, 0xFFFF}) {
      for (std::int32_t v : {kI32Min, -1, 0, 1, kI32Max}) {
        commands.push_back({node, word, v});
        statuses.push_back({node, word, v});
        velocities.push_back({node, v, kI32Max});
        velocities.push_back({node, kI32Min, v});
      }
    }
  }
  expect_round_trip(commands);
  expect_round_trip(statuses);
  expect_round_trip(velocities);
}

}  // namespace
}  // namespace zenith::can
