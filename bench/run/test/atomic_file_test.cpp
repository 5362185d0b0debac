// Results appear whole or not at all, and a write that fails says where.
#include "bench/run/atomic_file.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>

#include <fstream>
#include <sstream>
#include <string>

#include "tools/testing/test_dir.hpp"

namespace zenith::bench {
namespace {

std::string text_of(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, CommitPutsTheWholeFileInPlace) {
  const auto dir = testing::fresh_test_dir("zenith_bench_run");
  write_file_atomically(dir / "a.json", "{\"old\": 1}\n");
  {
    AtomicFile f(dir / "a.json");
    f.write("{\"new\": ");
    EXPECT_EQ(text_of(dir / "a.json"), "{\"old\": 1}\n") << "not yet in place";
    f.write("2}\n");
    f.commit();
  }
  EXPECT_EQ(text_of(dir / "a.json"), "{\"new\": 2}\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1)
      << "no temporary file left";
}

TEST(AtomicFile, WithoutCommitTheOldFileStays) {
  const auto dir = testing::fresh_test_dir("zenith_bench_run");
  write_file_atomically(dir / "a.json", "old\n");
  {
    AtomicFile f(dir / "a.json");
    f.write("half of the new");
  }
  EXPECT_EQ(text_of(dir / "a.json"), "old\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            1);
}

TEST(AtomicFile, AWriteThatDoesNotFitIsAnErrorNamingThePath) {
  const auto dir = testing::fresh_test_dir("zenith_bench_run");
  // A file-size limit fails writes as a full disk does (EFBIG instead of ENOSPC).
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string error;
  try {
    write_file_atomically(dir / "big.csv", std::string(100'000, 'x'));
  } catch (const WriteError& e) {
    error = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, old_handler);
  EXPECT_EQ(error, "cannot write " + (dir / "big.csv").string() + ": File too large");
  EXPECT_FALSE(std::filesystem::exists(dir / "big.csv"));
}

TEST(AtomicFile, AFolderThatIsAFileIsRefused) {
  const auto dir = testing::fresh_test_dir("zenith_bench_run");
  write_file_atomically(dir / "out", "a file\n");
  try {
    create_out_dir(dir / "out");
    FAIL() << "created a folder over a file";
  } catch (const WriteError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "out").string() + " exists and is not a folder");
  }
  EXPECT_THROW(create_out_dir(dir / "out" / "case"), WriteError);
  EXPECT_EQ(text_of(dir / "out"), "a file\n");
}

}  // namespace
}  // namespace zenith::bench
