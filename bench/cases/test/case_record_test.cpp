// `record:` (docs/test-cases.md, "record"): what a run keeps, the longer cases it allows, and the
// criteria it refuses because what they need is not kept; every refusal with file and line.
#include "bench/cases/case_record.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "acu.h"
#include "bench/cases/case_bounds.hpp"
#include "bench/cases/case_loader.hpp"
#include "bench/cases/test/case_files.hpp"
#include "plant_truth.h"

namespace zenith::bench {
namespace {

using test::load_error;
using test::test_dir;
using test::write_file;
using ::testing::HasSubstr;

// A case of `duration`, with `rest` from line 5 on.
std::string a_case(const std::string& duration, const std::string& rest) {
  return "name: a-case\ndescription: x\nduration_s: " + duration + "\ntrajectory: {kind: hold}\n" +
         rest;
}

TEST(CaseRecord, WithoutRecordEverySampleAndTheBusAreKept) {
  const TestCase tc = load_case(write_file(test_dir() / "c.yaml", a_case("20", "")));
  EXPECT_FALSE(tc.record.decimates());
  EXPECT_TRUE(tc.record.bus_log);
  EXPECT_EQ(kept_samples_per_s(tc.record), kSamplesPerSecondReserved);
}

TEST(CaseRecord, EveryAndBusLogAreRead) {
  const TestCase tc = load_case(
      write_file(test_dir() / "c.yaml", a_case("20", "record: {every_s: 0.5, bus_log: false}\n")));
  ASSERT_TRUE(tc.record.every_s);
  EXPECT_EQ(*tc.record.every_s, 0.5);
  EXPECT_EQ(tc.record.every_ns(), 500'000'000);
  EXPECT_FALSE(tc.record.bus_log);
  EXPECT_EQ(tc.record.line, 5);
  EXPECT_EQ(kept_samples_per_s(tc.record), 3u);
}

TEST(CaseRecord, BadFieldsAreRefusedWithFileAndLine) {
  const auto dir = test_dir();
  const auto error = [&](const std::string& record) {
    const auto path = write_file(dir / "c.yaml", a_case("20", "record:\n" + record));
    return std::make_pair(path.string(), load_error(path));
  };
  auto [path, e] = error("  every_s: 0.001\n");
  EXPECT_THAT(e, HasSubstr(path + ":6: record.every_s: expected a number in [0.01, 60]"));
  std::tie(path, e) = error("  every_s: 1\n  bus_log: maybe\n");
  EXPECT_THAT(e, HasSubstr(path + ":7: record.bus_log: expected"));
  std::tie(path, e) = error("  keep: all\n");
  EXPECT_THAT(e, HasSubstr(path + ":6: record.keep: unknown key"));
}

TEST(CaseRecord, ADayNeedsVirtualTimeADecimatedRecordAndNoBusLog) {
  const auto dir = test_dir();
  const std::string day = "86400";
  EXPECT_NO_THROW(load_case(
      write_file(dir / "day.yaml", a_case(day, "record: {every_s: 1, bus_log: false}\n"))));
  EXPECT_NO_THROW(load_case(
      write_file(dir / "fifth.yaml", a_case(day, "record: {every_s: 0.2, bus_log: false}\n"))));
  const char* refused[] = {"", "record: {every_s: 1}\n", "record: {bus_log: false}\n",
                           "record: {every_s: 0.1, bus_log: false}\n",
                           "time: realtime\nrecord: {every_s: 1, bus_log: false}\n"};
  for (const char* record : refused) {
    const auto path = write_file(dir / "c.yaml", a_case(day, record));
    EXPECT_THAT(load_error(path),
                HasSubstr(path.string() + ":3: duration_s: expected at most 7200 s, got \"86400\": "
                                          "a run reserves its recording up front"))
        << record;
    EXPECT_THAT(load_error(path), HasSubstr("record: {every_s: >= 0.2, bus_log: false}"));
  }
  const auto longer =
      write_file(dir / "long.yaml", a_case("86400.5", "record: {every_s: 1, bus_log: false}\n"));
  EXPECT_THAT(load_error(longer), HasSubstr(longer.string() + ":3: duration_s: expected at most "
                                                              "86400 s, got \"86400.5\""));
}

TEST(CaseRecord, ADayIsReservedWithinTheBudget) {
  CaseRecord r;
  r.every_s = kMinLongCaseEveryS;
  r.bus_log = false;
  EXPECT_TRUE(long_record_allowed(r, true));
  EXPECT_FALSE(long_record_allowed(r, false));
  // No frames: only the kept samples, at most 6 a second, for the day and 5 s.
  const double bytes =
      (kMaxLongCaseDurationS + 5) * static_cast<double>(kept_samples_per_s(r)) *
      static_cast<double>(sizeof(zenith_acu_AcuTelemetry) + sizeof(zenith_plant_PlantTruth));
  EXPECT_EQ(kept_samples_per_s(r), 6u);
  EXPECT_LE(bytes, static_cast<double>(kRecordingBudgetBytes) / 2);
}

TEST(CaseRecord, ACriterionOnWhatIsNotKeptIsRefusedAtItsLine) {
  const auto dir = test_dir();
  const auto error = [&](const std::string& record, const std::string& metric) {
    const auto path =
        write_file(dir / "c.yaml",
                   a_case("20", record +
                                    "criteria:\n  - {metric: pointing_error_rms_deg, max: 1}\n  - "
                                    "{metric: " +
                                    metric + ", max: 1}\n"));
    return std::make_pair(path.string(), load_error(path));
  };
  auto [path, e] = error("record: {bus_log: false}\n", "bus_load");
  EXPECT_THAT(e, HasSubstr(path + ":8: criteria[1].metric: bus_load cannot be judged with the "
                                  "record of line 5: it comes from the bus frames, and "
                                  "record.bus_log is false"));
  std::tie(path, e) = error("record: {every_s: 1}\n", "pointing_error_max_deg");
  EXPECT_THAT(e, HasSubstr(path + ":8: criteria[1].metric: pointing_error_max_deg cannot be "
                                  "judged with the record of line 5: it needs every telemetry "
                                  "or truth sample"));
  std::tie(path, e) = error("record: {every_s: 1}\n", "targets_missed");
  EXPECT_THAT(e, HasSubstr(":8: criteria[1].metric: targets_missed cannot be judged"));
  // What the kept samples or the counts give stays judged.
  for (const char* kept : {"telemetry_lost", "fault_latches", "loop_page_faults", "sync_late",
                           "command_error_rms_deg"}) {
    EXPECT_EQ(error("record: {every_s: 1, bus_log: false}\n", kept).second, "no error") << kept;
  }
  // A bus metric with the bus kept, decimated telemetry or not.
  EXPECT_EQ(error("record: {every_s: 1}\n", "bus_load").second, "no error");
}

}  // namespace
}  // namespace zenith::bench
