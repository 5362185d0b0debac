// A log read as a stream: frames in time order on each interface (a step back is an error with
// both lines and timestamps), errors that echo a bounded excerpt of their line, a FIFO refused
// unread, and a file that changes between two readings noticed.
#include "bench/replay/log_stream.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <future>

#include "bench/replay/replay_log.hpp"
#include "bench/replay/test/replay_test_util.hpp"

namespace zenith::bench::replay {
namespace {

using test::kLogStartNs;
using test::LogText;
using ::testing::HasSubstr;

std::string load_error(const std::filesystem::path& path, const can::InterfaceMap& map = {}) {
  try {
    load_log(path, map);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

TEST(LogStream, ATimestampGoingBackIsAnErrorNamingBothLines) {
  LogText text;
  text.line("(1700000000.001000) can0 080#");
  text.line("(1700000000.002000) can0 080#");
  text.line("# a comment");
  text.line("(1700000000.003000) can0 080#");
  text.line("(1700000000.002500) can0 080#");
  const auto path = text.write(test::test_dir() / "back.log");
  EXPECT_EQ(load_error(path),
            path.string() +
                ":5: timestamp (1700000000.002500) is before (1700000000.003000), the previous "
                "frame on can0 (line 4): a log's frames are in time order (two logs joined, or a "
                "clock that stepped back?)");
}

TEST(LogStream, TwoInterfacesMayInterleaveButEachIsInOrder) {
  LogText text;
  text.line("(1700000000.002000) can0 080#");
  text.line("(1700000000.001990) can1 080#");  // can1's socket read a little later
  text.line("(1700000000.003000) can1 080#");
  text.line("(1700000000.002010) can0 080#");
  const auto path = text.write(test::test_dir() / "two.log");
  EXPECT_EQ(load_log(path).frames.size(), 4u);
  // Renamed to one, each is still checked on its own.
  can::InterfaceMap all;
  all.add("*", "zenith0");
  EXPECT_EQ(load_log(path, all).frames.size(), 4u);
  text.line("(1700000000.002005) can0 080#");
  EXPECT_THAT(load_error(text.write(path), all),
              HasSubstr(":5: timestamp (1700000000.002005) is before (1700000000.002010), the "
                        "previous frame on can0 (line 4)"));
}

TEST(LogStream, AHugeLineIsEchoedAsABoundedExcerpt) {
  LogText text;
  text.line("(1700000000.001000) can0 080#");
  text.line("(1700000000.002000) can0 " + std::string(20 << 20, 'A'));  // 20 MB of frame
  text.line("(1700000000.003000) can0 080#" + std::string(500, '0'));   // a field too long
  text.line("(1700000000.004000) can0 080#");
  const RecordedLog log = load_log(text.write(test::test_dir() / "huge.log"));
  EXPECT_EQ(log.frames.size(), 2u);
  ASSERT_EQ(log.errors.size(), 2u);
  EXPECT_EQ(log.errors[0].line_number, 2u);
  EXPECT_THAT(log.errors[0].message,
              HasSubstr("a line of 20971545 bytes, longer than a candump -L line can be (1024): "
                        "\"(1700000000.002000) can0 AAAA"));
  EXPECT_THAT(log.errors[0].message, HasSubstr("AAAA…\" (20971545 bytes)"));
  EXPECT_LT(log.errors[0].message.size(), 300u);
  EXPECT_EQ(log.errors[1].line_number, 3u);
  EXPECT_THAT(log.errors[1].message,
              HasSubstr("field 3 has 504 characters, more than any field of a candump -L line"));
  EXPECT_LT(log.errors[1].message.size(), 300u);
  // A comment may be as long as it likes.
  LogText comment;
  comment.line("# " + std::string(5000, 'c'));
  comment.line("(1700000000.004000) can0 080#");
  const RecordedLog commented = load_log(comment.write(test::test_dir() / "comment.log"));
  EXPECT_EQ(commented.malformed_lines, 0u);
  EXPECT_EQ(commented.frames.size(), 1u);
}

TEST(LogStream, AFifoIsRefusedWithoutBeingRead) {
  const auto fifo = test::test_dir() / "bus.log";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto error = std::async(std::launch::async, [&] { return load_error(fifo); });
  if (error.wait_for(std::chrono::seconds(1)) != std::future_status::ready) {
    ADD_FAILURE() << "reading the FIFO blocked";
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);  // a writer releases it
    if (fd >= 0) ::close(fd);
  }
  EXPECT_EQ(error.get(), fifo.string() + ": cannot read the log: it is a FIFO, not a regular file");
}

TEST(LogFrames, EachReadingGivesTheSameFramesAndAChangedFileIsNoticed) {
  const auto path = test::synthetic_run(50).write(test::test_dir() / "run.log");
  const RecordedLog log = load_log(path);
  const std::vector<LoggedFrame> once = test::frames_of(log);
  const std::vector<LoggedFrame> twice = test::frames_of(log);
  ASSERT_EQ(once.size(), log.frames.size());
  ASSERT_EQ(twice.size(), once.size());
  for (std::size_t i = 0; i < once.size(); ++i) {
    EXPECT_EQ(once[i].t_ns, twice[i].t_ns);
    EXPECT_EQ(once[i].frame, twice[i].frame);
    EXPECT_EQ(once[i].line_number, twice[i].line_number);
  }
  EXPECT_EQ(once.back().line_number, log.frames.back().line_number);
  test::synthetic_run(49).write(path);  // the log is rewritten under the replay
  try {
    (void)test::frames_of(log);
    FAIL() << "no error";
  } catch (const LogError& e) {
    EXPECT_EQ(std::string(e.what()), "log " + path.string() + " changed since it was first read");
  }
}

TEST(LoadLog, UnknownIdentifiersAreCountedOneByOneUpToABound) {
  LogText text;
  for (std::uint32_t id = 0; id < 2000; ++id) {
    text.line(fmt::format("(1700000000.{:06d}) can0 {:08X}#00", id, 0x1000000 + id));
  }
  const RecordedLog log = load_log(text.write(test::test_dir() / "other-bus.log"));
  EXPECT_EQ(log.unknown_frames, 2000u);
  EXPECT_EQ(log.unknown_ids.size(), kMaxUnknownIds);
  EXPECT_EQ(log.unknown_frames_of_further_ids, 2000 - kMaxUnknownIds);
}

}  // namespace
}  // namespace zenith::bench::replay
