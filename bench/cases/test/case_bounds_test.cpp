// The documented bounds (docs/test-cases.md, "Bounds") are checked when a case loads: `validate`
// refuses what `run` could not do (a reservation of 1e12 s of recording, a fault after the end,
// a million-row table, more bus faults than the bus has rule slots), each with file, line and
// field.
#include "bench/cases/case_bounds.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "acu.h"
#include "bench/cases/case_loader.hpp"
#include "bench/cases/test/case_files.hpp"
#include "can_frames/bus/can_frame.hpp"
#include "can_frames/sim/shared_timeline.hpp"
#include "plant_truth.h"

namespace zenith::bench {
namespace {

using test::test_dir;
using test::write_file;
using ::testing::HasSubstr;

using test::load_error;

std::string with_duration(const std::string& duration, const std::string& rest = "") {
  return "name: a-case\ndescription: \"A case\"\nduration_s: " + duration +
         "\ntrajectory: {kind: hold}\n" + rest;
}

TEST(CaseBounds, TheLongestCaseIsRecordedWithinTheBudget) {
  // bench/run/case_session.cpp reserves 1400 frames and 105 telemetry and truth samples per
  // second of case, and 5 s more.
  const std::size_t bytes_per_s = kFramesPerSecondReserved * sizeof(can::TimedFrame) +
                                  kSamplesPerSecondReserved * (sizeof(zenith_acu_AcuTelemetry) +
                                                               sizeof(zenith_plant_PlantTruth));
  EXPECT_LE((kMaxCaseDurationS + 5) * static_cast<double>(bytes_per_s),
            static_cast<double>(kRecordingBudgetBytes));
  // No time of a case comes near the int64 nanoseconds' end (9.2e9 s), even summed over a table.
  EXPECT_LT(kMaxLongCaseDurationS * static_cast<double>(kMaxTableRows) * 1e9, 9.2e18);
  EXPECT_EQ(kMaxBusFaults, can::sim::kMaxFaultRules);
}

TEST(CaseBounds, DurationsOutsideTheBoundsAreRefusedWithFileLineAndField) {
  const auto dir = test_dir();
  for (const char* huge : {"1e12", "1e308", "7200.5"}) {
    const auto path = write_file(dir / "long.yaml", with_duration(huge));
    EXPECT_THAT(
        load_error(path),
        HasSubstr(path.string() + ":3: duration_s: expected at most 7200 s, got \"" + huge + "\""));
  }
  for (const char* tiny : {"1.5", "0.001"}) {
    const auto path = write_file(dir / "short.yaml", with_duration(tiny, "start_s: 0\n"));
    EXPECT_THAT(load_error(path),
                HasSubstr(path.string() + ":3: duration_s: expected at least 2 s, got \"" + tiny +
                          "\": the timing metrics leave out the first second"));
  }
  EXPECT_NO_THROW(load_case(write_file(dir / "max.yaml", with_duration("7200"))));
  EXPECT_NO_THROW(load_case(write_file(dir / "min.yaml", with_duration("2"))));
}

TEST(CaseBounds, AFaultMustActWithinTheCase) {
  const auto dir = test_dir();
  for (const char* target :
       {"encoder_2, kind: dropout", "bus, kind: frame_loss", "controller, kind: crash"}) {
    const auto path = write_file(
        dir / "late.yaml",
        with_duration("20", std::string("faults:\n  - {at_s: 1, target: encoder_1, kind: "
                                        "dropout}\n  - {at_s: 50, target: ") +
                                target + "}\n"));
    EXPECT_THAT(load_error(path),
                HasSubstr(path.string() + ":7: faults[1].at_s: 50 s is not within the case (from "
                                          "0 to duration_s 20 s)"))
        << target;
  }
  EXPECT_THAT(load_error(write_file(
                  dir / "end.yaml",
                  with_duration("20", "faults:\n  - {at_s: 20, target: drive_1, kind: stop}\n"))),
              HasSubstr(":6: faults[0].at_s: 20 s is not within the case"));
  EXPECT_THAT(
      load_error(write_file(dir / "restart.yaml",
                            with_duration("20",
                                          "faults:\n  - {at_s: 5, target: controller, kind: "
                                          "crash, restart_after_s: 1e12}\n"))),
      HasSubstr(":6: faults[0].restart_after_s: expected at most 86400 s"));
  EXPECT_THAT(load_error(write_file(dir / "bus.yaml",
                                    with_duration("20",
                                                  "faults:\n  - {at_s: 5, duration_s: 1e300, "
                                                  "target: bus, kind: frame_loss}\n"))),
              HasSubstr(":6: faults[0].duration_s: expected at most 86400 s"));
}

TEST(CaseBounds, AtMostAsManyBusFaultsAsTheBusHasRuleSlots) {
  const auto dir = test_dir();
  std::string faults = "faults:\n";
  for (std::size_t i = 0; i < kMaxBusFaults; ++i) {
    faults += "  - {at_s: 1, target: bus, kind: frame_loss, id: 0x181, probability: 0.1}\n";
  }
  faults += "  - {at_s: 1, target: encoder_2, kind: dropout}\n";  // a plant fault takes no slot
  EXPECT_EQ(load_case(write_file(dir / "full.yaml", with_duration("20", faults))).faults.size(),
            kMaxBusFaults + 1);
  faults += "  - {at_s: 2, target: bus, kind: frame_delay, delay_ms: 1}\n";
  const auto path = write_file(dir / "over.yaml", with_duration("20", faults));
  EXPECT_THAT(load_error(path), HasSubstr(path.string() + ":263: faults[257]: more than 256 bus "
                                                          "faults: each is a rule of the built-in "
                                                          "bus, which has 256 rule slots"));
}

TEST(CaseBounds, AnEphemerisOfAMillionRowsIsRefusedAtItsFirstRowTooMany) {
  const auto dir = test_dir();
  std::string csv = "t_s,az_deg,el_deg\n";
  for (int i = 0; i < 1'000'000; ++i) csv += fmt::format("{:.2f},1,45\n", i * 0.01);
  write_file(dir / "big.csv", csv);
  const auto path = write_file(
      dir / "case.yaml",
      "name: a-case\ndescription: x\nduration_s: 20\ntrajectory: {kind: ephemeris, file: "
      "big.csv}\n");
  EXPECT_THAT(load_error(path), HasSubstr((dir / "big.csv").string() +
                                          ":100002: more than 100000 rows: the controller takes "
                                          "at most that many"));
  EXPECT_THAT(load_error(path), HasSubstr("(the ephemeris of " + path.string() + ":4)"));
  csv.resize(csv.find(fmt::format("\n{:.2f},", 100'000 * 0.01)) + 1);  // exactly the bound
  write_file(dir / "big.csv", csv);
  const TestCase loaded = load_case(path);
  EXPECT_EQ(std::get<EphemerisTrajectory>(loaded.trajectory).points.size(), kMaxTableRows);
}

TEST(CaseBounds, TrajectoryTimesStayWithinTheLongestCase) {
  const auto dir = test_dir();
  const auto error = [&](const std::string& trajectory, const std::string& csv = "") {
    if (!csv.empty()) write_file(dir / "t.csv", csv);
    return load_error(write_file(
        dir / "case.yaml",
        "name: a-case\ndescription: x\nduration_s: 20\ntrajectory: " + trajectory + "\n"));
  };
  EXPECT_THAT(error("{kind: step, from: {az_deg: 0, el_deg: 40}, to: {az_deg: 0, el_deg: 45}, "
                    "at_s: 1e300}"),
              HasSubstr(":4: trajectory.at_s: expected at most 86400 s"));
  EXPECT_THAT(error("{kind: step, from: {az_deg: 0, el_deg: 40}, to: {az_deg: 0, el_deg: 45}, "
                    "at_s: 19}"),
              HasSubstr(":4: trajectory.at_s: the step comes at 20 s of case time (start_s 1 + "
                        "at_s 19), not before the case ends (duration_s 20)"));
  EXPECT_THAT(error("{kind: points, points: [{az_deg: 0, el_deg: 40, dwell_s: 1e20}]}"),
              HasSubstr("trajectory.points[0].dwell_s: expected at most 86400 s"));
  EXPECT_THAT(error("{kind: scan, start: {az_deg: 0, el_deg: 40}, rate_deg_s: {az: 0, el: 0}, "
                    "duration_s: 1e10}"),
              HasSubstr("trajectory.duration_s: expected at most 86400 s"));
  EXPECT_THAT(
      error("{kind: ephemeris, file: t.csv}", "t_s,az_deg,el_deg\n1,1,45\n1e12,1,45\n"),
      HasSubstr("t.csv:3: t_s: must be at most 86400 (the longest case), got 1000000000000"));
  EXPECT_THAT(error("{kind: ephemeris, file: t.csv}", "t_s,az_deg,el_deg\n30,1,45\n40,1,45\n"),
              HasSubstr(":4: trajectory.file: the table's first row is at 30 s, not before the "
                        "case ends (duration_s 20): the case would have no target"));
}

}  // namespace
}  // namespace zenith::bench
