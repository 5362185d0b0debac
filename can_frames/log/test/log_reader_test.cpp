// The reader on a golden log of mixed good and bad lines, on streams, and with remapping.
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

#include "can_frames/log/frame_text.hpp"
#include "can_frames/log/log_reader.hpp"

namespace zenith::can {
namespace {

const std::filesystem::path kGoldenLog =
    std::filesystem::path(ZENITH_CAN_LOG_TEST_DATA) / "mixed_good_and_bad.log";

struct ExpectedRecord {
  std::size_t line;
  std::int64_t t_ns;
  const char* iface;
  const char* frame;
  LogDirection direction = LogDirection::kUnspecified;
};

TEST(LogReader, GoldenLogKeepsGoodLinesAndReportsBadOnesByNumber) {
  const LogContents log = read_log_file(kGoldenLog);
  const ExpectedRecord expected[] = {
      {3, 1'700'000'000'000'000'000, "can0", "080#"},
      {4, 1'700'000'000'000'125'000, "can0", "185#45230100"},
      {5, 1'700'000'000'000'250'000, "can0", "286#00102700"},
      {8, 1'700'000'000'002'000'000, "can0", "605#R8"},
      {10, 1'700'000'000'004'000'000, "can1", "12345678#DEADBEEF"},
      {11, 1'700'000'000'005'000'000, "vcan0", "20000080#0000000000000000"},
      {16, 1'700'000'000'008'000'000, "can0", "701#05"},
      {17, 1'700'000'000'009'000'000, "can0", "701#05"},
      {19, 500'000'000, "can0", "0000ABCD#01", LogDirection::kTx},
      {20, 750'000'000, "can0", "20000080#"},
      {21, 875'000'000, "can0", "123#R", LogDirection::kRx},
      {25, 1'700'000'000'013'000'000, "can0", "204#AA"},  // last line, no newline
  };
  ASSERT_EQ(log.records.size(), std::size(expected));
  for (std::size_t i = 0; i < log.records.size(); ++i) {
    const LogRecord& r = log.records[i];
    const ExpectedRecord& e = expected[i];
    SCOPED_TRACE(e.line);
    EXPECT_EQ(r.line_number, e.line);
    EXPECT_EQ(r.t_ns, e.t_ns);
    EXPECT_EQ(r.iface, e.iface);
    EXPECT_EQ(format_frame(r.frame), e.frame);
    EXPECT_EQ(r.direction, e.direction);
  }

  const LogLineError expected_errors[] = {
      {7,
       "frame '123##1DEADBEEF': CAN FD frame ('##') not supported: Zenith's bus is classic CAN "
       "only"},
      {9,
       "frame '585#4300100': data byte 4 (column 11) has only one hex digit: data needs an even "
       "number of digits"},
      {12, "expected '(timestamp) interface frame', found 1 field"},
      {13, "expected '(timestamp) interface frame', found 2 fields"},
      {14,
       "frame '800#00': standard identifier 0x800 exceeds 0x7FF (an extended id takes 8 hex "
       "digits)"},
      {18, "timestamp '(1700000000.0100000001)' has 10 fraction digits; expected 1 to 9"},
      {22, "unexpected 'Q' after the frame (a direction is R or T)"},
      {23, "frame '1G3#00': identifier: 'G' (column 2) is not a hex digit"},
      {24,
       "frame '203#0102030405060708090A': more than 8 data bytes (column 21): classic CAN "
       "carries at most 8"},
  };
  ASSERT_EQ(log.errors.size(), std::size(expected_errors));
  for (std::size_t i = 0; i < log.errors.size(); ++i) {
    EXPECT_EQ(log.errors[i].line_number, expected_errors[i].line_number);
    EXPECT_EQ(log.errors[i].message, expected_errors[i].message);
  }
  EXPECT_EQ(log.malformed_lines, std::size(expected_errors));
  EXPECT_EQ(log.skipped_lines, 4u);  // lines 1, 2, 6, 15
  EXPECT_EQ(log.lines, 25u);
  EXPECT_EQ(log.records.size() + log.errors.size() + log.skipped_lines, log.lines);
}

TEST(LogReader, StreamsLineByLineWithCounters) {
  std::istringstream in(
      "(1.000000) can0 001#01\r\n"
      "\r\n"
      "bad line here\n"
      "(2.000000) can0 002#02\n");
  LogReader reader(in);
  LogRecord r;
  ASSERT_TRUE(reader.next(r));
  EXPECT_EQ(r.line_number, 1u);
  EXPECT_EQ(r.frame.id, 0x001u);
  EXPECT_EQ(reader.records_read(), 1u);
  ASSERT_TRUE(reader.next(r));
  EXPECT_EQ(r.line_number, 4u);
  EXPECT_EQ(r.t_ns, 2'000'000'000);
  EXPECT_EQ(reader.skipped_lines(), 1u);
  EXPECT_EQ(reader.malformed_lines(), 1u);
  ASSERT_EQ(reader.errors().size(), 1u);
  EXPECT_EQ(reader.errors()[0].line_number, 3u);
  EXPECT_FALSE(reader.next(r));
  EXPECT_EQ(reader.lines_read(), 4u);
  EXPECT_FALSE(reader.stream_failed());
}

TEST(LogReader, StoresAtMostMaxErrorsButCountsAll) {
  std::string text;
  for (int i = 0; i < 50; ++i) text += "nonsense\n";
  text += "(1.0) can0 123#\n";
  std::istringstream in(text);
  LogReaderOptions options;
  options.max_stored_errors = 10;
  const LogContents log = read_log(in, std::move(options));
  EXPECT_EQ(log.errors.size(), 10u);
  EXPECT_EQ(log.errors.back().line_number, 10u);
  EXPECT_EQ(log.malformed_lines, 50u);
  ASSERT_EQ(log.records.size(), 1u);
  EXPECT_EQ(log.records[0].line_number, 51u);
}

TEST(LogReader, MissingFileThrowsNamingIt) {
  try {
    read_log_file("/nonexistent/zenith.log");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "cannot open log /nonexistent/zenith.log: No such file or directory");
  }
}

TEST(InterfaceMap, ExactNamesWinOverTheWildcard) {
  InterfaceMap map;
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.map("can0"), "can0");
  map.add("can0", "vcan0");
  EXPECT_FALSE(map.empty());
  EXPECT_EQ(map.map("can0"), "vcan0");
  EXPECT_EQ(map.map("can1"), "can1");
  map.add("*", "vcan9");
  EXPECT_EQ(map.map("can0"), "vcan0");
  EXPECT_EQ(map.map("can1"), "vcan9");
  map.add("can0", "vcan5");  // replaces
  EXPECT_EQ(map.map("can0"), "vcan5");
}

TEST(InterfaceMap, SpecsFromTheCommandLine) {
  InterfaceMap map;
  std::string error;
  EXPECT_TRUE(map.add_spec("can0=vcan0", &error));
  EXPECT_TRUE(map.add_spec("*=vcan1", &error));
  EXPECT_EQ(map.map("can0"), "vcan0");
  EXPECT_EQ(map.map("slcan0"), "vcan1");
  for (const char* bad : {"can0", "=vcan0", "can0=", ""}) {
    EXPECT_FALSE(map.add_spec(bad, &error)) << bad;
    EXPECT_EQ(error, std::string("interface mapping '") + bad + "': expected OLD=NEW or *=NEW");
  }
}

TEST(LogReader, RemapsInterfacesOnRead) {
  const std::string text =
      "(1.0) can0 001#\n"
      "(2.0) can1 002#\n"
      "(3.0) vcan3 003#\n";
  {
    std::istringstream in(text);
    LogReaderOptions options;
    options.interface_map.add("can0", "vcan0");
    const LogContents log = read_log(in, std::move(options));
    ASSERT_EQ(log.records.size(), 3u);
    EXPECT_EQ(log.records[0].iface, "vcan0");
    EXPECT_EQ(log.records[1].iface, "can1");
    EXPECT_EQ(log.records[2].iface, "vcan3");
  }
  {
    std::istringstream in(text);
    LogReaderOptions options;
    options.interface_map.add("*", "vcan0");
    options.interface_map.add("can1", "vcan1");
    const LogContents log = read_log(in, std::move(options));
    ASSERT_EQ(log.records.size(), 3u);
    EXPECT_EQ(log.records[0].iface, "vcan0");
    EXPECT_EQ(log.records[1].iface, "vcan1");
    EXPECT_EQ(log.records[2].iface, "vcan0");
  }
}

}  // namespace
}  // namespace zenith::can
