// Logs written by python-can's CanutilsLogWriter ("%f" times, " R"/" T" directions, error
// frames as "20000080#"): the committed fixture data/python_can_canutils.log (python-can 4.1.0),
// and the same run written now by the installed python-can, when there is one.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "bench/replay/compare.hpp"
#include "bench/replay/test/replay_test_util.hpp"

namespace zenith::bench::replay {
namespace {

const std::filesystem::path kData(ZENITH_REPLAY_TEST_DATA);

/// What make_python_can_log.py writes, as the replay sees it.
void check_python_can_run(const RecordedLog& log) {
  EXPECT_EQ(log.malformed_lines, 0u);
  ASSERT_EQ(log.frames.size(), 59u);
  EXPECT_EQ(log.start_ns, 1'700'000'000'000'000'000);
  const LoggedFrame first = *log.frames.begin();
  EXPECT_EQ(first.side, Side::kController);  // NMT start
  EXPECT_EQ(first.iface, "can0");
  EXPECT_EQ(log.controller_frames, 1u + 5 * 4);  // NMT, 5 × (SYNC + 3 RPDO1)
  EXPECT_EQ(log.plant_frames, 6u + 5 * 6);       // heartbeats, 5 × 6 TPDO1
  EXPECT_EQ(log.unknown_frames, 2u);
  const std::map<std::uint32_t, std::size_t> unknown{{0x7E5, 1}, {0x20000080, 1}};
  EXPECT_EQ(log.unknown_ids, unknown);

  const ControllerOutput out = controller_cycles(log.frames);
  EXPECT_TRUE(out.bad_frames.empty());
  ASSERT_EQ(out.cycles.size(), 5u);
  std::vector<ControllerCycle> expected = test::cycles(5, 5'000'000);
  for (std::size_t k = 0; k < 5; ++k) {
    const ControllerCycle& c = out.cycles[k];
    EXPECT_EQ(c.sync_ns, expected[k].sync_ns) << k;  // µs-exact through "%f"
    EXPECT_EQ(c.sync_counter_or_none, k + 1);
    for (std::size_t d = 0; d < 3; ++d) {
      ASSERT_TRUE(c.drives[d].has_value());
      EXPECT_EQ(c.drives[d]->t_ns,
                c.sync_ns + 2'000'000 + static_cast<std::int64_t>(d + 1) * 10'000);
      expected[k].drives[d]->t_ns = c.drives[d]->t_ns;
    }
  }
  // test::cycles has the same targets and controlwords: the outputs agree.
  EXPECT_TRUE(compare(out.cycles, expected).agree) << describe(compare(out.cycles, expected));
}

TEST(PythonCanLog, CommittedFixture) {
  check_python_can_run(load_log(kData / "python_can_canutils.log"));
}

TEST(PythonCanLog, WrittenNowByTheInstalledPythonCan) {
  const std::filesystem::path python(ZENITH_SYSTEM_PYTHON);
  if (!std::filesystem::exists(python)) GTEST_SKIP() << "no " << python;
  const auto out = test::test_dir() / "python_can.log";
  const std::string command = python.string() + " " + (kData / "make_python_can_log.py").string() +
                              " " + out.string() + " > /dev/null";
  const int status = std::system(command.c_str());
  ASSERT_NE(status, -1);
  ASSERT_TRUE(WIFEXITED(status)) << command;
  if (WEXITSTATUS(status) == 77) GTEST_SKIP() << "python-can is not installed for " << python;
  ASSERT_EQ(WEXITSTATUS(status), 0) << command;
  check_python_can_run(load_log(out));
}

}  // namespace
}  // namespace zenith::bench::replay
