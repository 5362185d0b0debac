// Log lines and their timestamps: exact to the nanosecond, every writer's dialect accepted.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "can_frames/log/frame_text.hpp"
#include "can_frames/log/log_line.hpp"
#include "can_frames/log/log_timestamp.hpp"

namespace zenith::can {
namespace {

std::int64_t parsed_ns(std::string_view text) {
  std::int64_t t_ns = -42;
  std::string error;
  EXPECT_TRUE(parse_log_timestamp(text, t_ns, &error)) << text << ": " << error;
  return t_ns;
}

std::string timestamp_error(std::string_view text) {
  std::int64_t t_ns = -42;
  std::string error;
  EXPECT_FALSE(parse_log_timestamp(text, t_ns, &error)) << text;
  EXPECT_EQ(t_ns, -42);
  return error;
}

TEST(LogTimestamp, ParsesExactlyToTheNanosecond) {
  EXPECT_EQ(parsed_ns("(1700000000.123456)"), 1'700'000'000'123'456'000);
  EXPECT_EQ(parsed_ns("(1700000000.123456789)"), 1'700'000'000'123'456'789);
  EXPECT_EQ(parsed_ns("(1700000000.1)"), 1'700'000'000'100'000'000);
  EXPECT_EQ(parsed_ns("(0000000001.000001)"), 1'000'001'000);
  EXPECT_EQ(parsed_ns("(0.0)"), 0);
  EXPECT_EQ(parsed_ns("(9223372036.854775807)"), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(parsed_ns("(-1.5)"), -1'500'000'000);
  // Values a double cannot hold: 1700000000.000000001 is 1700000000 in binary64.
  EXPECT_EQ(parsed_ns("(1700000000.000000001)"), 1'700'000'000'000'000'001);
  EXPECT_EQ(parsed_ns("(1700000000.999999999)"), 1'700'000'000'999'999'999);
}

TEST(LogTimestamp, FormatsLikeCandump) {
  EXPECT_EQ(format_log_timestamp(1'700'000'000'123'456'789).view(), "(1700000000.123456)");
  EXPECT_EQ(format_log_timestamp(0).view(), "(0000000000.000000)");
  EXPECT_EQ(format_log_timestamp(1'000'999).view(), "(0000000000.001000)");
  EXPECT_EQ(format_log_timestamp(-1'500'000'000).view(), "(-0000000001.500000)");
  EXPECT_EQ(format_log_timestamp(std::numeric_limits<std::int64_t>::min()).view(),
            "(-9223372036.854775)");
  EXPECT_EQ(format_log_timestamp(std::numeric_limits<std::int64_t>::min()).size,
            kMaxLogTimestampLength);
  // Microsecond values round-trip exactly.
  for (const std::int64_t t : {std::int64_t{0}, std::int64_t{1'000}, std::int64_t{59'999'999'000},
                               std::int64_t{1'700'000'000'000'001'000}, std::int64_t{-7'000}}) {
    EXPECT_EQ(parsed_ns(format_log_timestamp(t).view()), t);
  }
}

// The digits written by hand are fmt's "({}{:010}.{:06})" of the seconds and microseconds.
TEST(LogTimestamp, TheSameTextAsTheFormatString) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200000; ++i) {
    const int shift = 1 + static_cast<int>(rng() % 63);  // 0 <= t <= INT64_MAX
    const std::int64_t t = static_cast<std::int64_t>(rng() >> shift);
    for (const std::int64_t v : {t, -t}) {
      const std::uint64_t m =
          v < 0 ? std::uint64_t{0} - static_cast<std::uint64_t>(v) : static_cast<std::uint64_t>(v);
      const std::string want = fmt::format("({}{:010}.{:06})", v < 0 ? "-" : "", m / 1'000'000'000,
                                           (m % 1'000'000'000) / 1'000);
      ASSERT_EQ(format_log_timestamp(v).view(), want) << v;
    }
  }
}

TEST(LogTimestamp, MalformedTimestampsAreRefused) {
  EXPECT_EQ(timestamp_error("1700000000.123456"),
            "timestamp '1700000000.123456' is not of the form (seconds.fraction)");
  EXPECT_EQ(timestamp_error("(1700000000.123456"),
            "timestamp '(1700000000.123456' is not of the form (seconds.fraction)");
  EXPECT_EQ(timestamp_error("(1700000000)"), "timestamp '(1700000000)' has no '.' and fraction");
  EXPECT_EQ(timestamp_error("(.5)"), "timestamp '(.5)' has no digits before the '.'");
  EXPECT_EQ(timestamp_error("(1.)"), "timestamp '(1.)' has 0 fraction digits; expected 1 to 9");
  EXPECT_EQ(timestamp_error("(1.1234567890)"),
            "timestamp '(1.1234567890)' has 10 fraction digits; expected 1 to 9");
  EXPECT_EQ(timestamp_error("(17x0.5)"), "timestamp: 'x' (column 4) is not a decimal digit");
  EXPECT_EQ(timestamp_error("(-17.5e)"), "timestamp: 'e' (column 7) is not a decimal digit");
  EXPECT_EQ(timestamp_error("(1.2.3)"), "timestamp: '.' (column 5) is not a decimal digit");
  EXPECT_EQ(timestamp_error("(9223372036.854775808)"),
            "timestamp '(9223372036.854775808)' is out of range (beyond year 2262)");
  EXPECT_EQ(timestamp_error("(99999999999999999999.0)"),
            "timestamp '(99999999999999999999.0)' is out of range (beyond year 2262)");
}

CanFrame sdo_reply() {
  CanFrame f;
  f.id = 0x585;
  f.len = 4;
  f.data = {0x43, 0x00, 0x10, 0x00};
  return f;
}

TEST(LogLine, FormatAndParseRoundTrip) {
  const std::string line = format_log_line(1'700'000'000'123'456'000, "can0", sdo_reply());
  EXPECT_EQ(line, "(1700000000.123456) can0 585#43001000");
  LogRecord r;
  std::string error;
  ASSERT_EQ(parse_log_line(line, r, &error), LogLineKind::kRecord) << error;
  EXPECT_EQ(r.t_ns, 1'700'000'000'123'456'000);
  EXPECT_EQ(r.iface, "can0");
  EXPECT_EQ(r.frame, sdo_reply());
  EXPECT_EQ(r.direction, LogDirection::kUnspecified);
}

TEST(LogLine, AcceptsCandumpAndPythonCanDialects) {
  struct Case {
    const char* line;
    std::int64_t t_ns;
    const char* iface;
    const char* frame;
    LogDirection direction;
  };
  const Case cases[] = {
      // candump -L, padded interface names when logging several (candump's "%*s").
      {"(1700000000.123456) can0 585#43001000", 1'700'000'000'123'456'000, "can0", "585#43001000",
       LogDirection::kUnspecified},
      {"(1700000000.123456)  can0 585#43001000\n", 1'700'000'000'123'456'000, "can0",
       "585#43001000", LogDirection::kUnspecified},
      {"(1700000000.123456) vcan10 12345678#\r\n", 1'700'000'000'123'456'000, "vcan10", "12345678#",
       LogDirection::kUnspecified},
      // python-can CanutilsLogWriter: "%f" timestamps, " R"/" T", error frames without data
      // and without a direction, remote frames as "R" without length.
      {"(0.000000) vcan0 123#DEADBEEF R", 0, "vcan0", "123#DEADBEEF", LogDirection::kRx},
      {"(12.500000) can1 0000ABCD#01 T", 12'500'000'000, "can1", "0000ABCD#01", LogDirection::kTx},
      {"(3.250000) can0 20000080#", 3'250'000'000, "can0", "20000080#", LogDirection::kUnspecified},
      {"(3.250000) can0 123#R R", 3'250'000'000, "can0", "123#R", LogDirection::kRx},
      {"\t(3.25)\tcan0\t123#\t", 3'250'000'000, "can0", "123#", LogDirection::kUnspecified},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.line);
    LogRecord r;
    std::string error;
    ASSERT_EQ(parse_log_line(c.line, r, &error), LogLineKind::kRecord) << error;
    EXPECT_EQ(r.t_ns, c.t_ns);
    EXPECT_EQ(r.iface, c.iface);
    EXPECT_EQ(format_frame(r.frame), c.frame);
    EXPECT_EQ(r.direction, c.direction);
  }
}

TEST(LogLine, BlankAndCommentLinesAreSkipped) {
  LogRecord r;
  std::string error;
  for (const char* line : {"", "\n", "   \t ", "\r\n", "# a comment", "   # indented comment",
                           "#(1700000000.123456) can0 123#"}) {
    EXPECT_EQ(parse_log_line(line, r, &error), LogLineKind::kSkipped) << line;
  }
}

TEST(LogLine, MalformedLinesSayWhy) {
  struct Case {
    const char* line;
    const char* message;
  };
  const Case cases[] = {
      {"(1700000000.123456)", "expected '(timestamp) interface frame', found 1 field"},
      {"(1700000000.123456) can0", "expected '(timestamp) interface frame', found 2 fields"},
      {"1700000000.123456 can0 123#00",
       "timestamp '1700000000.123456' is not of the form (seconds.fraction)"},
      {"(1700000000.123456) can0 123#0G",
       "frame '123#0G': data byte 1: 'G' (column 6) is not a "
       "hex digit"},
      {"(1700000000.123456) can0 123##1AA",
       "frame '123##1AA': CAN FD frame ('##') not supported: Zenith's bus is classic CAN only"},
      {"(1700000000.123456) can0 123#00 X",
       "unexpected 'X' after the frame (a direction is R or T)"},
      {"(1700000000.123456) can0 123#00 R extra",
       "unexpected 'extra' after the frame and direction"},
      {"(1700000000.123456) can0 123 #00", "frame '123': no '#' in '123': expected <id>#<data>"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.line);
    LogRecord r;
    std::string error;
    EXPECT_EQ(parse_log_line(c.line, r, &error), LogLineKind::kMalformed);
    EXPECT_EQ(error, c.message);
  }
}

}  // namespace
}  // namespace zenith::can
