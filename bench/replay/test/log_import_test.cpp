// A synthetic log's faults found by import_log: a silent encoder, an EMCY from a drive, a
// drive's heartbeat gap, a SYNC gap; and the case text it writes loads as a case.
#include "bench/replay/log_import.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "bench/cases/case_loader.hpp"
#include "bench/replay/test/replay_test_util.hpp"
#include "can_frames/frames/emcy.hpp"
#include "can_frames/frames/nmt.hpp"

namespace zenith::bench::replay {
namespace {

using test::add_cycle;
using test::kCycleNs;
using test::kLogStartNs;
using test::LogText;
using test::test_dir;
using ::testing::HasSubstr;

TEST(LogImport, FindsTheFaultsTheLogShows) {
  LogText log;
  for (std::int64_t k = 0; k < 500; ++k) {
    if (k >= 300 && k < 320) continue;  // no SYNC (nor anything) for 200 ms at 3 s
    add_cycle(log, k);
    // Drive 1's heartbeat every 100 ms, silent from 1.0 s to 2.0 s.
    if (k % 10 == 0 && !(k > 100 && k < 200)) {
      log.frame(kLogStartNs + k * kCycleNs + 5'000'000,
                can::encode(can::Heartbeat{1, can::NmtState::kOperational}));
    }
    if (k == 400) {  // an EMCY from drive 2 at 4.007 s
      can::Emergency e;
      e.node = 2;
      e.error_code = 0x2310;
      log.frame(kLogStartNs + 4'000'000'000LL + 7'000'000, can::encode(e));
    }
  }
  const auto dir = test_dir();
  const RecordedLog rec = load_log(log.write(dir / "faults.log"));
  const ImportedCase c = import_log(rec, "faults");
  std::vector<std::string> found;
  for (const auto& f : c.faults) found.push_back(f.target + " " + f.kind);
  EXPECT_THAT(found, ::testing::Contains("drive_1 heartbeat_stop"));
  EXPECT_THAT(found, ::testing::Contains("drive_2 drive_fault"));
  EXPECT_THAT(found, ::testing::Contains("bus frame_loss"));
  for (const auto& f : c.faults) {
    if (f.kind == "heartbeat_stop") {
      EXPECT_NEAR(f.at_s, 1.105, 0.011);
      ASSERT_TRUE(f.duration_s);
      EXPECT_NEAR(*f.duration_s, 0.9, 0.011);
    }
    if (f.kind == "drive_fault") {
      EXPECT_EQ(f.code, 0x2310u);
    }
    if (f.kind == "frame_loss") {
      EXPECT_NEAR(f.at_s, 3.0, 0.011);
    }
  }
  // The encoders were never silent except in the SYNC gap, which is the bus fault's.
  EXPECT_EQ(std::count_if(c.faults.begin(), c.faults.end(),
                          [](const ImportedFault& f) { return f.kind == "dropout"; }),
            3);  // each encoder is silent with the rest of the bus at 3 s
  // The case text loads like any other.
  std::ofstream(dir / "faults.csv") << ephemeris_csv(c);
  std::ofstream(dir / "faults.yaml") << case_yaml(c, "faults.log", "faults.csv");
  if (c.ephemeris.size() >= 2) {
    EXPECT_NO_THROW((void)load_case(dir / "faults.yaml"));
  } else {
    const TestCase tc = load_case(dir / "faults.yaml");
    EXPECT_EQ(tc.faults.size(), c.faults.size());
  }
}

TEST(LogImport, ACleanLogHasNoFaultsAndAnEncoderSilentToTheEndIsADropout) {
  LogText log;
  for (std::int64_t k = 0; k < 300; ++k) add_cycle(log, k);
  const auto dir = test_dir();
  EXPECT_TRUE(import_log(load_log(log.write(dir / "clean.log")), "clean").faults.empty());
  // Encoder 3 (node 0x13, TPDO1 0x193) silent from 2 s on.
  std::stringstream in(log.text);
  LogText cut;
  for (std::string line; std::getline(in, line);) {
    const bool late = line.compare(1, 10, "1700000002") >= 0;
    if (!(late && line.find(" 193#") != std::string::npos)) cut.line(line);
  }
  const ImportedCase c = import_log(load_log(cut.write(dir / "cut.log")), "cut");
  ASSERT_EQ(c.faults.size(), 1u);
  EXPECT_EQ(c.faults[0].target, "encoder_3");
  EXPECT_EQ(c.faults[0].kind, "dropout");
  EXPECT_FALSE(c.faults[0].duration_s);
  EXPECT_NEAR(c.faults[0].at_s, 2.0, 0.011);
  EXPECT_THAT(case_yaml(c, "cut.log", "cut.csv"), HasSubstr("target: encoder_3, kind: dropout}"));
}

TEST(LogImport, OneInterfaceOfATwoBusLogIsKept) {
  LogText log;
  for (std::int64_t k = 0; k < 20; ++k) add_cycle(log, k);
  log.frame(kLogStartNs + 1'000'000, can::encode(can::Sync{}), "can1");
  const auto dir = test_dir();
  RecordedLog rec = load_log(log.write(dir / "two.log"));
  const std::size_t all = rec.frames.size();
  keep_interface(rec, "zenith0");
  EXPECT_EQ(rec.frames.size(), all - 1);
  EXPECT_EQ(rec.plant_frames + rec.controller_frames + rec.unknown_frames, rec.frames.size());
  try {
    keep_interface(rec, "can7");
    FAIL() << "no such interface";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("it has zenith0"));
  }
}

}  // namespace
}  // namespace zenith::bench::replay
