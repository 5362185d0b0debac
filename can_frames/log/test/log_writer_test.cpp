// The writer: candump -L lines to FILE* and ostream, flushing by log time, no allocation per
// line, and what it writes reads back.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "can_frames/log/frame_text.hpp"
#include "can_frames/log/log_reader.hpp"
#include "can_frames/log/log_writer.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::can {
namespace {

CanFrame frame(std::uint32_t id, std::uint8_t flags, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.flags = flags;
  for (const std::uint8_t b : bytes) f.data[f.len++] = b;
  return f;
}

/// A temporary file path, removed at the end of the test.
class TempLog {
 public:
  TempLog() {
    char name[] = "/tmp/zenith-log-test-XXXXXX";
    const int fd = mkstemp(name);
    EXPECT_GE(fd, 0);
    close(fd);
    path_ = name;
  }
  ~TempLog() { std::filesystem::remove(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::string contents() const {
    std::ifstream in(path_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  std::filesystem::path path_;
};

// A line longer than the writer's line buffer (a long interface name) is written whole.
TEST(LogWriter, ALineLongerThanItsBufferIsWrittenWhole) {
  const std::string iface(150, 'x');
  std::ostringstream out;
  LogWriter writer(out);
  EXPECT_TRUE(writer.write(1'700'000'000'123'456'789, iface, frame(0x185, 0, {0x45, 0x23})));
  EXPECT_TRUE(writer.write(1'700'000'000'123'456'790, "can0", frame(0x185, 0, {0x45})));
  EXPECT_EQ(out.str(),
            "(1700000000.123456) " + iface + " 185#4523\n(1700000000.123456) can0 185#45\n");
}

TEST(LogWriter, WritesCandumpLinesToAStream) {
  std::ostringstream out;
  LogWriter writer(out);
  EXPECT_TRUE(writer.write(1'700'000'000'123'456'789, "can0", frame(0x185, 0, {0x45, 0x23})));
  EXPECT_TRUE(
      writer.write(1'700'000'000'200'000'000, "vcan0", frame(0x1ABCDEF0, kFlagExtended, {})));
  EXPECT_TRUE(writer.write(1'700'000'000'300'000'000, "can0", frame(0x605, kFlagRtr, {})));
  EXPECT_EQ(writer.lines_written(), 3u);
  EXPECT_TRUE(writer.ok());
  EXPECT_EQ(out.str(),
            "(1700000000.123456) can0 185#4523\n"
            "(1700000000.200000) vcan0 1ABCDEF0#\n"
            "(1700000000.300000) can0 605#R\n");
}

TEST(LogWriter, FlushesByLogTime) {
  TempLog log;
  std::FILE* f = std::fopen(log.path().c_str(), "w");
  ASSERT_NE(f, nullptr);
  static std::array<char, 1 << 16> buffer;  // big enough that stdio never flushes on its own
  std::setvbuf(f, buffer.data(), _IOFBF, buffer.size());
  {
    LogWriter writer(f, {.flush_interval_ns = 1'000'000'000});
    writer.write(10'000'000'000, "can0", frame(0x001, 0, {}));
    EXPECT_EQ(log.contents(), "(0000000010.000000) can0 001#\n") << "the first line is flushed";
    writer.write(10'500'000'000, "can0", frame(0x002, 0, {}));
    writer.write(10'999'999'999, "can0", frame(0x003, 0, {}));
    EXPECT_EQ(log.contents(), "(0000000010.000000) can0 001#\n") << "held until 1 s of log time";
    writer.write(11'000'000'000, "can0", frame(0x004, 0, {}));
    EXPECT_EQ(writer.lines_written(), 4u);
    EXPECT_EQ(log.contents().size(), 4 * 30u);
    writer.write(11'000'000'001, "can0", frame(0x005, 0, {}));
    EXPECT_EQ(log.contents().size(), 4 * 30u);
    writer.write(5'000'000'000, "can0", frame(0x006, 0, {}));  // time went back: flush
    EXPECT_EQ(log.contents().size(), 6 * 30u);
    writer.write(5'000'000'001, "can0", frame(0x007, 0, {}));
    EXPECT_EQ(log.contents().size(), 6 * 30u);
  }
  EXPECT_EQ(log.contents().size(), 7 * 30u) << "the destructor flushes";
  std::fclose(f);
}

TEST(LogWriter, FlushIntervalZeroFlushesEveryLine) {
  TempLog log;
  LogWriter writer(log.path(), {.flush_interval_ns = 0});
  for (int i = 0; i < 3; ++i) {
    writer.write(i, "can0", frame(0x100, 0, {}));
    EXPECT_EQ(log.contents().size(), (i + 1) * 30u);
  }
}

TEST(LogWriter, OpeningAMissingDirectoryThrows) {
  EXPECT_THROW(LogWriter("/nonexistent/dir/x.log"), std::runtime_error);
}

TEST(LogWriter, ReportsSinkErrors) {
  std::FILE* full = std::fopen("/dev/full", "w");
  if (full == nullptr) GTEST_SKIP() << "no /dev/full";
  std::setvbuf(full, nullptr, _IONBF, 0);
  {
    LogWriter writer(full);
    EXPECT_FALSE(writer.write(0, "can0", frame(0x100, 0, {})));
    EXPECT_FALSE(writer.ok());
  }
  std::fclose(full);
}

TEST(LogWriter, WritingALineDoesNotAllocate) {
  std::FILE* f = std::fopen("/dev/null", "w");
  ASSERT_NE(f, nullptr);
  static std::array<char, 4096> buffer;
  std::setvbuf(f, buffer.data(), _IOFBF, buffer.size());
  {
    LogWriter writer(f, {.flush_interval_ns = 0});
    const CanFrame error_frame = frame(0x80, kFlagError, {1, 2, 3, 4, 5, 6, 7, 8});
    writer.write(0, "can0", error_frame);  // warm-up
    const long before = zenith::testing::allocation_count();
    for (int i = 0; i < 1000; ++i) writer.write(i * 1'000'000, "vcan0", error_frame);
    EXPECT_EQ(zenith::testing::allocation_count(), before);
  }
  std::fclose(f);
}

TEST(LogWriter, WhatItWritesReadsBack) {
  const std::vector<CanFrame> frames = {
      frame(0x000, 0, {}),
      frame(0x080, 0, {0x01}),
      frame(0x7FF, 0, {1, 2, 3, 4, 5, 6, 7, 8}),
      frame(0x1FFFFFFF, kFlagExtended, {0xFF}),
      frame(0x00000001, kFlagExtended, {}),
      frame(0x605, kFlagRtr, {}),
      frame(0x12345678, kFlagExtended | kFlagRtr, {}),
      frame(0x004, kFlagError, {0, 4, 0, 0, 0, 0, 0, 0}),
  };
  TempLog log;
  {
    LogWriter writer(log.path());
    for (std::size_t i = 0; i < frames.size(); ++i) {
      writer.write(1'700'000'000'000'000'000 + static_cast<std::int64_t>(i) * 1'234'567,
                   i % 2 ? "can1" : "can0", frames[i]);
    }
  }
  const LogContents read = read_log_file(log.path());
  ASSERT_EQ(read.records.size(), frames.size());
  EXPECT_TRUE(read.errors.empty());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(read.records[i].frame, frames[i]) << format_frame(frames[i]);
    const std::int64_t t_ns = 1'700'000'000'000'000'000 + static_cast<std::int64_t>(i) * 1'234'567;
    EXPECT_EQ(read.records[i].t_ns, t_ns / 1000 * 1000) << "microseconds, truncated";
    EXPECT_EQ(read.records[i].iface, i % 2 ? "can1" : "can0");
    EXPECT_EQ(read.records[i].line_number, i + 1);
  }
}

}  // namespace
}  // namespace zenith::can
