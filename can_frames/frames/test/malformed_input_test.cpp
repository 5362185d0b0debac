// Every malformed-input class against every decoder: wrong identifier (function code, node 0,
// extended, error frame, beyond 11 bits), remote request, too short, too long, and the
// frame-specific bad values. Also: decoders read nothing past `len` and leave their output
// alone on failure.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "can_frames/frames/test/frame_examples.hpp"

namespace zenith::can {
namespace {

using testing::base_frame;
using testing::decode_as;
using testing::kAllFrameTypes;
using testing::make_frame;

constexpr DecodeResult kWrongId{DecodeStatus::kWrongId};
constexpr DecodeResult kWrongLength{DecodeStatus::kWrongLength};
constexpr DecodeResult kUnsupported{DecodeStatus::kUnsupported};
constexpr DecodeResult bad_value_at(int byte) {
  return {DecodeStatus::kBadValue, static_cast<std::int8_t>(byte)};
}

std::string name_of(FrameType type) { return std::string(frame_spec(type).name); }

TEST(MalformedInput, BaseFramesAreValid) {
  for (FrameType type : kAllFrameTypes) {
    EXPECT_EQ(decode_as(type, base_frame(type)), DecodeResult{}) << name_of(type);
  }
}

TEST(MalformedInput, WrongFunctionCodeIsWrongId) {
  constexpr std::uint16_t kFunctionCodes[] = {0x000, 0x080, 0x100, 0x180, 0x200, 0x280,
                                              0x300, 0x380, 0x400, 0x480, 0x500, 0x580,
                                              0x600, 0x680, 0x700, 0x780};
  for (FrameType type : kAllFrameTypes) {
    const FrameSpec& spec = frame_spec(type);
    const bool abort = type == FrameType::kSdoClientAbort || type == FrameType::kSdoServerAbort;
    for (std::uint16_t fc : kFunctionCodes) {
      if (fc == spec.id_base) continue;
      // The abort decoder takes both SDO channels.
      if (abort && (fc == kIdSdoClientToServerBase || fc == kIdSdoServerToClientBase)) continue;
      CanFrame f = base_frame(type);
      f.id = fc | node_of(f.id);
      EXPECT_EQ(decode_as(type, f), kWrongId) << name_of(type) << " on 0x" << std::hex << f.id;
    }
  }
}

TEST(MalformedInput, NodeOutsideRangeOrFixedIdOffByOneIsWrongId) {
  for (FrameType type : kAllFrameTypes) {
    const FrameSpec& spec = frame_spec(type);
    CanFrame f = base_frame(type);
    if (spec.plus_node) {
      f.id = spec.id_base;  // node 0
    } else {
      f.id = spec.id_base + 1;
    }
    EXPECT_EQ(decode_as(type, f), kWrongId) << name_of(type);
  }
}

TEST(MalformedInput, ExtendedErrorAndOversizedIdsAreWrongId) {
  for (FrameType type : kAllFrameTypes) {
    for (std::uint8_t flags : std::initializer_list<std::uint8_t>{
             kFlagExtended, kFlagError, std::uint8_t(kFlagExtended | kFlagRtr)}) {
      CanFrame f = base_frame(type);
      f.flags = flags;
      EXPECT_EQ(decode_as(type, f), kWrongId) << name_of(type) << " flags " << int(flags);
    }
    CanFrame f = base_frame(type);
    f.id |= 0x800;  // not an 11-bit id, though its low bits match
    EXPECT_EQ(decode_as(type, f), kWrongId) << name_of(type);
  }
}

TEST(MalformedInput, RemoteRequestIsUnsupported) {
  for (FrameType type : kAllFrameTypes) {
    CanFrame f = base_frame(type);
    f.flags = kFlagRtr;
    EXPECT_EQ(decode_as(type, f), kUnsupported) << name_of(type);
    f.len = 0;
    EXPECT_EQ(decode_as(type, f), kUnsupported) << name_of(type);
  }
}

TEST(MalformedInput, TooShortAndTooLongAreWrongLength) {
  for (FrameType type : kAllFrameTypes) {
    const FrameSpec& spec = frame_spec(type);
    std::vector<std::uint8_t> lengths{static_cast<std::uint8_t>(spec.max_len + 1), 9, 15, 255};
    if (spec.min_len > 0) {
      lengths.push_back(0);
      lengths.push_back(static_cast<std::uint8_t>(spec.min_len - 1));
    }
    for (std::uint8_t len : lengths) {
      if (len == 9 && spec.max_len == 8) continue;  // already max_len + 1
      CanFrame f = base_frame(type);
      f.len = len;
      EXPECT_EQ(decode_as(type, f), kWrongLength) << name_of(type) << " len " << int(len);
    }
  }
}

TEST(MalformedInput, NmtBadValues) {
  for (std::uint8_t command : std::initializer_list<std::uint8_t>{0x00, 0x03, 0x7F, 0x83, 0xFF}) {
    EXPECT_EQ(testing::decode_with<NmtFrame>(make_frame(0x000, {command, 0})), bad_value_at(0))
        << int(command);
  }
  for (std::uint8_t node : std::initializer_list<std::uint8_t>{128, 200, 255}) {
    EXPECT_EQ(testing::decode_with<NmtFrame>(make_frame(0x000, {0x01, node})), bad_value_at(1))
        << int(node);
  }
}

TEST(MalformedInput, HeartbeatUnknownStateIsBadValue) {
  for (std::uint8_t state :
       std::initializer_list<std::uint8_t>{1, 2, 3, 6, 126, 128, 0x84, 0x85, 0xFF}) {
    EXPECT_EQ(testing::decode_with<Heartbeat>(make_frame(0x701, {state})), bad_value_at(0))
        << int(state);
  }
}

TEST(MalformedInput, SyncCounterOutside1To240IsBadValue) {
  for (std::uint8_t counter : std::initializer_list<std::uint8_t>{0, 241, 255}) {
    EXPECT_EQ(testing::decode_with<Sync>(make_frame(0x080, {counter})), bad_value_at(0))
        << int(counter);
  }
  EXPECT_EQ(testing::decode_with<Sync>(make_frame(0x080, {1, 0})), kWrongLength);
}

TEST(MalformedInput, SdoCommandOfAnotherFrameTypeIsBadValueAtByte0) {
  struct Case {
    FrameType type;
    std::uint8_t command;
  };
  const Case cases[] = {
      {FrameType::kSdoDownloadRequest, 0x40},  {FrameType::kSdoDownloadRequest, 0x80},
      {FrameType::kSdoDownloadRequest, 0xE3},  {FrameType::kSdoDownloadRequest, 0x03},
      {FrameType::kSdoUploadRequest, 0x23},    {FrameType::kSdoUploadRequest, 0x60},
      {FrameType::kSdoClientAbort, 0x40},      {FrameType::kSdoUploadResponse, 0x60},
      {FrameType::kSdoUploadResponse, 0x23},   {FrameType::kSdoDownloadResponse, 0x43},
      {FrameType::kSdoDownloadResponse, 0x80}, {FrameType::kSdoServerAbort, 0x60},
      {FrameType::kSdoServerAbort, 0xE0},
  };
  for (const Case& c : cases) {
    CanFrame f = base_frame(c.type);
    f.data[0] = c.command;
    EXPECT_EQ(decode_as(c.type, f), bad_value_at(0))
        << name_of(c.type) << " command 0x" << std::hex << int(c.command);
  }
}

TEST(MalformedInput, SdoSegmentedInitiateIsUnsupported) {
  // e = 0: normal (segmented) transfer, with or without a size.
  for (std::uint8_t command : std::initializer_list<std::uint8_t>{0x20, 0x21}) {
    EXPECT_EQ(testing::decode_with<SdoDownloadRequest>(
                  make_frame(0x601, {command, 0x00, 0x20, 0, 0x10, 0, 0, 0})),
              kUnsupported);
  }
  for (std::uint8_t command : std::initializer_list<std::uint8_t>{0x40, 0x41}) {
    EXPECT_EQ(testing::decode_with<SdoUploadResponse>(
                  make_frame(0x581, {command, 0x00, 0x20, 0, 0x10, 0, 0, 0})),
              kUnsupported);
  }
}

TEST(MalformedInput, SdoReservedBitsAndBytesAreIgnored) {
  SdoUploadRequest request;
  EXPECT_EQ(decode(make_frame(0x601, {0x5F, 0x41, 0x60, 0x00, 1, 2, 3, 4}), request),
            DecodeResult{});
  EXPECT_EQ(request, (SdoUploadRequest{1, 0x6041, 0}));
  SdoUploadResponse response;  // bytes past the indicated size are undefined
  EXPECT_EQ(decode(make_frame(0x581, {0x4F, 0x41, 0x60, 0x00, 0x05, 0xAA, 0xBB, 0xCC}), response),
            DecodeResult{});
  EXPECT_EQ(response, (SdoUploadResponse{1, 0x6041, 0, 1, 0x05}));
}

TEST(MalformedInput, BytesPastLenAreNeverRead) {
  // Each frame is valid at its len; the bytes after it would be invalid if read.
  CanFrame sync = make_frame(0x080, {});
  sync.data.fill(0xFF);  // counter 255 would be a bad value
  Sync s{7};
  EXPECT_EQ(decode(sync, s), DecodeResult{});
  EXPECT_EQ(s.counter, 0);

  CanFrame heartbeat = make_frame(0x711, {0x05});
  for (int i = 1; i < 8; ++i) heartbeat.data[i] = 0xFF;
  Heartbeat hb;
  EXPECT_EQ(decode(heartbeat, hb), DecodeResult{});
  EXPECT_EQ(hb, (Heartbeat{0x11, NmtState::kOperational}));

  CanFrame position = make_frame(0x191, {0x39, 0x30, 0x00, 0x00});
  for (int i = 4; i < 8; ++i) position.data[i] = 0xFF;
  EncoderPosition p;
  EXPECT_EQ(decode(position, p), DecodeResult{});
  EXPECT_EQ(p.position_counts, 12345u);

  CanFrame command = make_frame(0x201, {0x0F, 0x00, 0x01, 0x00, 0x00, 0x00});
  command.data[6] = command.data[7] = 0xFF;
  DriveCommand c;
  EXPECT_EQ(decode(command, c), DecodeResult{});
  EXPECT_EQ(c, (DriveCommand{1, 0x000F, 1}));
}

TEST(MalformedInput, OutputIsUntouchedOnFailure) {
  const DriveStatus sentinel{99, 0xBEEF, -42};
  DriveStatus out = sentinel;
  EXPECT_EQ(decode(make_frame(0x181, {1, 2, 3, 4}), out), kWrongLength);
  EXPECT_EQ(out, sentinel);
  Heartbeat hb{9, NmtState::kStopped};
  EXPECT_EQ(decode(make_frame(0x701, {0x42}), hb), bad_value_at(0));
  EXPECT_EQ(hb, (Heartbeat{9, NmtState::kStopped}));
}

TEST(DecodeStatus, NamesAreSnakeCase) {
  EXPECT_EQ(to_string(DecodeStatus::kOk), "ok");
  EXPECT_EQ(to_string(DecodeStatus::kWrongId), "wrong_id");
  EXPECT_EQ(to_string(DecodeStatus::kWrongLength), "wrong_length");
  EXPECT_EQ(to_string(DecodeStatus::kBadValue), "bad_value");
  EXPECT_EQ(to_string(DecodeStatus::kUnsupported), "unsupported");
}

}  // namespace
}  // namespace zenith::can
