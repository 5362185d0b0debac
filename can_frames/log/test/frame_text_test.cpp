// The frame text grammar against can-utils' lib.c: every form round-trips, every malformed
// class is refused with a message naming what and where.
#include <gtest/gtest.h>

#include <string>

#include "can_frames/log/frame_text.hpp"

namespace zenith::can {
namespace {

CanFrame make(std::uint32_t id, std::uint8_t flags, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.flags = flags;
  for (const std::uint8_t b : bytes) f.data[f.len++] = b;
  return f;
}

CanFrame parsed(std::string_view text) {
  CanFrame f;
  std::string error;
  EXPECT_TRUE(parse_frame(text, f, &error)) << text << ": " << error;
  return f;
}

std::string parse_error(std::string_view text) {
  CanFrame f = make(0x7EE, 0, {0xAA});
  const CanFrame before = f;
  std::string error;
  EXPECT_FALSE(parse_frame(text, f, &error)) << text;
  EXPECT_EQ(f, before) << "a failed parse must leave the frame untouched: " << text;
  return error;
}

struct RoundTrip {
  const char* text;
  CanFrame frame;
};

TEST(FrameText, EveryFormRoundTrips) {
  const RoundTrip cases[] = {
      {"185#45230100", make(0x185, 0, {0x45, 0x23, 0x01, 0x00})},
      {"000#", make(0x000, 0, {})},
      {"7FF#0102030405060708", make(0x7FF, 0, {1, 2, 3, 4, 5, 6, 7, 8})},
      {"080#00", make(0x080, 0, {0x00})},
      {"12345678#DEADBEEF", make(0x12345678, kFlagExtended, {0xDE, 0xAD, 0xBE, 0xEF})},
      {"00000123#", make(0x123, kFlagExtended, {})},
      {"1FFFFFFF#FF", make(0x1FFFFFFF, kFlagExtended, {0xFF})},
      {"123#R", make(0x123, kFlagRtr, {})},
      {"1ABCDEF0#R", make(0x1ABCDEF0, kFlagExtended | kFlagRtr, {})},
      {"20000080#0000000000000000", make(0x80, kFlagError, {0, 0, 0, 0, 0, 0, 0, 0})},
      {"20000004#0004000000000000", make(0x04, kFlagError, {0, 0x04, 0, 0, 0, 0, 0, 0})},
      {"20000080#", make(0x80, kFlagError, {})},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    EXPECT_EQ(format_frame(c.frame), c.text);
    EXPECT_EQ(parsed(c.text), c.frame);
    EXPECT_TRUE(is_valid(c.frame));
  }
  // Remote requests with a length: "R" and one digit; the data bytes are not part of it.
  for (std::uint8_t len = 1; len <= 8; ++len) {
    CanFrame rtr = make(0x605, kFlagRtr, {});
    rtr.len = len;
    const std::string text = "605#R" + std::to_string(len);
    EXPECT_EQ(format_frame(rtr), text);
    EXPECT_EQ(parsed(text), rtr);
  }
}

TEST(FrameText, AcceptsWhatCandumpAccepts) {
  // Lower-case hex, '.' separators (also trailing), 'r' for remote, raw DLC suffix.
  EXPECT_EQ(parsed("1a5#de.ad.BE.ef"), make(0x1A5, 0, {0xDE, 0xAD, 0xBE, 0xEF}));
  EXPECT_EQ(parsed("123#.11.22."), make(0x123, 0, {0x11, 0x22}));
  EXPECT_EQ(parsed("123#1122.33"), make(0x123, 0, {0x11, 0x22, 0x33}));
  EXPECT_EQ(parsed("123#r"), make(0x123, kFlagRtr, {}));
  EXPECT_EQ(parsed("123#1122334455667788_C"),
            make(0x123, 0, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88}));
  CanFrame rtr8 = make(0x123, kFlagRtr, {});
  rtr8.len = 8;
  EXPECT_EQ(parsed("123#R8_F"), rtr8);
}

TEST(FrameText, FormatsUpperCaseAndClampsInvalidFramesLikeCandump) {
  EXPECT_EQ(format_frame(make(0x2bc, 0, {0xab, 0xcd})), "2BC#ABCD");
  CanFrame too_long = make(0x123, 0, {1, 2, 3, 4, 5, 6, 7, 8});
  too_long.len = 12;
  EXPECT_EQ(format_frame(too_long), "123#0102030405060708");
  EXPECT_EQ(format_frame(make(0x923, 0, {})), "123#");  // 11-bit mask
  EXPECT_EQ(format_frame(make(0x80, kFlagError | kFlagRtr, {})), "20000080#");
  EXPECT_EQ(format_frame_text(make(0x80, kFlagError, {0, 0, 0, 0, 0, 0, 0, 0})).size,
            kMaxFrameTextLength);
}

TEST(FrameText, MalformedFramesSayWhatAndWhere) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"", "empty frame"},
      {"123", "no '#' in '123': expected <id>#<data>"},
      {"12#00",
       "identifier '12' has 2 characters; expected 3 hex digits (standard) or 8 (extended)"},
      {"1234#00",
       "identifier '1234' has 4 characters; expected 3 hex digits (standard) or 8 (extended)"},
      {"#00", "identifier '' has 0 characters; expected 3 hex digits (standard) or 8 (extended)"},
      {"1G3#00", "identifier: 'G' (column 2) is not a hex digit"},
      {"800#00", "standard identifier 0x800 exceeds 0x7FF (an extended id takes 8 hex digits)"},
      {"FFF#", "standard identifier 0xFFF exceeds 0x7FF (an extended id takes 8 hex digits)"},
      {"40000123#00", "extended identifier 0x40000123 exceeds 0x1FFFFFFF"},
      {"80000123#00", "extended identifier 0x80000123 exceeds 0x1FFFFFFF"},
      {"A0000080#00",
       "error frame identifier 0xA0000080 has bits above the error flag 0x20000000 set"},
      {"123##1DEADBEEF", "CAN FD frame ('##') not supported: Zenith's bus is classic CAN only"},
      {"12345678##0", "CAN FD frame ('##') not supported: Zenith's bus is classic CAN only"},
      {"123#DEADBEEG", "data byte 4: 'G' (column 12) is not a hex digit"},
      {"123#X0", "data byte 1: 'X' (column 5) is not a hex digit"},
      {"123#DEA",
       "data byte 2 (column 7) has only one hex digit: data needs an even number of digits"},
      {"123#DE..AD", "data byte 2: '.' (column 8) is not a hex digit"},
      {"123#DE AD", "data byte 2: ' ' (column 7) is not a hex digit"},
      {"123#0102030405060708090A",
       "more than 8 data bytes (column 21): classic CAN carries at most 8"},
      {"123#01_9", "data byte 2: '_' (column 7) is not a hex digit"},
      {"123#0102030405060708_3", "raw DLC '3' (column 22) must be a hex digit 9..F"},
      {"123#0102030405060708_9A",
       "raw DLC suffix at column 21: expected '_' and one hex digit 9..F at the end"},
      {"123#R9", "remote request length '9' (column 6): expected one digit 0..8"},
      {"123#RX", "remote request length 'X' (column 6): expected one digit 0..8"},
      {"123#R12", "unexpected '2' (column 7) after the remote request"},
      {"123#R2_9", "unexpected '_' (column 7) after the remote request"},
      {"20000080#R", "an error frame cannot be a remote request"},
      {"123#\x01", "data byte 1: '\\x01' (column 5) is not a hex digit"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    EXPECT_EQ(parse_error(c.text), c.message);
  }
  // No error string wanted: still refused, nothing written.
  CanFrame f;
  EXPECT_FALSE(parse_frame("zzz#", f, nullptr));
}

}  // namespace
}  // namespace zenith::can
