// What is not a regular file is refused before it is read: a FIFO as a case, an ephemeris or the
// requirements would block the bench until a writer came, a device would never end. And a line
// of any length costs the reader no more than its bound.
#include "bench/cases/input_file.hpp"

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <future>

#include "bench/cases/case_loader.hpp"
#include "bench/cases/line_reader.hpp"
#include "bench/cases/requirement_set.hpp"
#include "bench/cases/test/case_files.hpp"

namespace zenith::bench {
namespace {

using test::test_dir;
using test::write_file;
using ::testing::HasSubstr;

std::filesystem::path make_fifo(const std::filesystem::path& path) {
  EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0) << path;
  return path;
}

// `read` run with a deadline: should it block on the FIFO, a writer comes and goes to release
// it, and the test fails.
std::string error_within_a_second(const std::filesystem::path& fifo,
                                  const std::function<void()>& read) {
  auto done = std::async(std::launch::async, [&]() -> std::string {
    try {
      read();
    } catch (const std::exception& e) {
      return e.what();
    }
    return "no error";
  });
  if (done.wait_for(std::chrono::seconds(1)) != std::future_status::ready) {
    ADD_FAILURE() << "reading " << fifo << " blocked";
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
  }
  return done.get();
}

TEST(InputFile, AFifoAsTheCaseIsRefusedWithoutBlocking) {
  const auto fifo = make_fifo(test_dir() / "case.yaml");
  EXPECT_THAT(error_within_a_second(fifo, [&] { load_case(fifo); }),
              HasSubstr(fifo.string() + ": cannot read the case: it is a FIFO, not a regular "
                                        "file"));
}

TEST(InputFile, AFifoInAFolderOfCasesIsNamedNotSkipped) {
  const auto dir = test_dir();
  write_file(dir / "a.yaml", "");
  const auto fifo = make_fifo(dir / "b.yaml");
  const auto found = find_cases({dir.string()});
  EXPECT_EQ(found, (std::vector<std::filesystem::path>{dir / "a.yaml", fifo}));
  EXPECT_THAT(error_within_a_second(fifo, [&] { load_case(found[1]); }),
              HasSubstr("it is a FIFO, not a regular file"));
}

TEST(InputFile, AFifoAsTheEphemerisIsRefusedAtTheCasesLine) {
  const auto dir = test_dir();
  const auto fifo = make_fifo(dir / "pass.csv");
  const auto path = write_file(
      dir / "case.yaml",
      "name: a-case\ndescription: x\nduration_s: 20\ntrajectory: {kind: ephemeris, file: "
      "pass.csv}\n");
  EXPECT_THAT(error_within_a_second(fifo, [&] { load_case(path); }),
              HasSubstr(path.string() + ":4: trajectory.file: cannot open \"" + fifo.string() +
                        "\": it is a FIFO, not a regular file"));
}

TEST(InputFile, AFifoAsTheRequirementsIsRefused) {
  const auto fifo = make_fifo(test_dir() / "requirements.md");
  EXPECT_THAT(error_within_a_second(fifo, [&] { load_requirements(fifo); }),
              HasSubstr("cannot read the requirements: it is a FIFO, not a regular file"));
}

TEST(InputFile, DevicesAndDirectoriesAreRefused) {
  EXPECT_THAT(error_within_a_second("/dev/zero", [] { load_case("/dev/zero"); }),
              HasSubstr("/dev/zero: cannot read the case: it is a character device, not a "
                        "regular file"));
  const auto dir = test_dir();
  EXPECT_THAT(error_within_a_second(dir, [&] { InputFile(dir, "log"); }),
              HasSubstr(dir.string() + ": cannot read the log: it is a directory"));
  EXPECT_THAT(error_within_a_second(dir, [&] { InputFile(dir / "none", "log"); }),
              HasSubstr("cannot read the log: No such file or directory"));
}

TEST(InputFile, AFileReadWholeHasABound) {
  const auto path = write_file(test_dir() / "big.yaml", std::string(17 << 20, '#'));
  EXPECT_THAT(error_within_a_second(path, [&] { load_case(path); }),
              HasSubstr(path.string() + ": cannot read the case: 17825792 bytes, more than "
                                        "16777216"));
  EXPECT_EQ(read_input_file(write_file(test_dir() / "small.txt", "abc\n"), "text", 4), "abc\n");
}

TEST(LineReader, ALongLineKeepsItsHeadAndLengthInTheSameMemory) {
  std::string text = "first\n";
  text += std::string(20 << 20, 'x') + "\n";
  for (int i = 0; i < 100'000; ++i) text += "a short line\n";
  text += "last, without a line end";
  const auto path = write_file(test_dir() / "lines.txt", text);
  InputFile file(path, "text");
  LineReader reader(file, 100);
  const std::size_t footprint = reader.footprint_bytes();
  InputLine line;
  ASSERT_TRUE(reader.next(line));
  EXPECT_EQ(line.text, "first");
  EXPECT_FALSE(line.too_long());
  ASSERT_TRUE(reader.next(line));
  EXPECT_TRUE(line.too_long());
  EXPECT_EQ(line.bytes, std::size_t{20} << 20);
  EXPECT_EQ(line.text, std::string(100, 'x'));
  EXPECT_EQ(line.number, 2u);
  std::size_t shorts = 0;
  while (reader.next(line) && line.text == "a short line") ++shorts;
  EXPECT_EQ(shorts, 100'000u);
  EXPECT_EQ(line.text, "last, without a line end");
  EXPECT_EQ(line.number, 100'003u);
  EXPECT_FALSE(reader.next(line));
  // 20 MB and 100 000 lines later, the reader holds what it held at the start.
  EXPECT_EQ(reader.footprint_bytes(), footprint);
  EXPECT_LT(footprint, 200'000u);
}

}  // namespace
}  // namespace zenith::bench
