#include "bench/cases/case_loader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bench/cases/test/case_files.hpp"

namespace zenith::bench {
namespace {

using test::test_dir;
using test::write_file;
using ::testing::HasSubstr;

constexpr const char* kHeader = R"(name: a-case
description: "A case"
duration_s: 20
)";

using test::load_error;

TEST(CaseLoader, ReadsEveryTopLevelField) {
  const auto dir = test_dir();
  const auto path = write_file(dir / "case.yaml", R"(name: overhead-leo-pass
description: "An overhead LEO pass"
tags: [accuracy, pass, leo_500-km]
time: realtime
duration_s: 70
start_s: 2.5
trajectory:
  kind: hold
  az_deg: 10
  el_deg: 45
plant:
  profile: typical
  seed: 7
  drives: {backlash_deg: 0.01}
faults:
  - {at_s: 10, duration_s: 2, target: encoder1, kind: dropout, extra: 3}
controller:
  mode: joint
  config:
    loop: {rate_hz: 100}
criteria:
  - {metric: pointing_error_rms_deg, max: 0.01, window: {from_s: 10}}
  - metric: deadline_misses
    min: 0
)");
  const TestCase tc = load_case(path);
  EXPECT_EQ(tc.source, path);
  EXPECT_EQ(tc.name, "overhead-leo-pass");
  EXPECT_EQ(tc.description, "An overhead LEO pass");
  EXPECT_EQ(tc.tags, (std::vector<std::string>{"accuracy", "pass", "leo_500-km"}));
  EXPECT_EQ(tc.time, TimeMode::kRealtime);
  EXPECT_DOUBLE_EQ(tc.duration_s, 70.0);
  EXPECT_DOUBLE_EQ(tc.start_s, 2.5);
  EXPECT_EQ(trajectory_kind(tc.trajectory), "hold");
  EXPECT_EQ(tc.trajectory_line, 8);
  const auto& hold = std::get<HoldTrajectory>(tc.trajectory);
  ASSERT_TRUE(hold.at.has_value());
  EXPECT_DOUBLE_EQ(hold.at->az_deg, 10.0);
  EXPECT_DOUBLE_EQ(hold.at->el_deg, 45.0);
  EXPECT_EQ(tc.plant.line, 12);
  EXPECT_EQ(tc.plant.node["drives"]["backlash_deg"].as<double>(), 0.01);
  EXPECT_EQ(tc.plant_profile, "typical");
  EXPECT_EQ(tc.plant_seed, 7);
  ASSERT_EQ(tc.faults.size(), 1U);
  EXPECT_DOUBLE_EQ(tc.faults[0].at_s, 10.0);
  EXPECT_EQ(tc.faults[0].target, "encoder1");
  EXPECT_EQ(tc.faults[0].kind, "dropout");
  EXPECT_EQ(tc.faults[0].node.line, 16);
  EXPECT_EQ(tc.faults[0].node.node["extra"].as<int>(), 3);
  EXPECT_EQ(tc.controller_mode, ControllerMode::kJoint);
  EXPECT_EQ(tc.controller_config.node["loop"]["rate_hz"].as<int>(), 100);
  ASSERT_EQ(tc.criteria.size(), 2U);
  EXPECT_EQ(tc.criteria[0].metric, "pointing_error_rms_deg");
  EXPECT_EQ(tc.criteria[0].bound, Criterion::Bound::kMax);
  EXPECT_DOUBLE_EQ(tc.criteria[0].value, 0.01);
  ASSERT_TRUE(tc.criteria[0].window.has_value());
  EXPECT_DOUBLE_EQ(tc.criteria[0].window->from_s, 10.0);
  EXPECT_DOUBLE_EQ(tc.criteria[0].window->to_s, 70.0);
  EXPECT_EQ(tc.criteria[1].bound, Criterion::Bound::kMin);
  EXPECT_EQ(tc.criteria[1].line, 23);
}

TEST(CaseLoader, Defaults) {
  const auto dir = test_dir();
  const TestCase tc =
      load_case(write_file(dir / "case.yaml", std::string(kHeader) + "trajectory: {kind: hold}\n"));
  EXPECT_TRUE(tc.tags.empty());
  EXPECT_EQ(tc.time, TimeMode::kVirtual);
  EXPECT_DOUBLE_EQ(tc.start_s, 1.0);
  EXPECT_FALSE(std::get<HoldTrajectory>(tc.trajectory).at.has_value());
  EXPECT_TRUE(tc.plant.node.IsNull() || !tc.plant.node.IsDefined());
  EXPECT_FALSE(tc.plant_profile.has_value());
  EXPECT_EQ(tc.controller_mode, ControllerMode::kWorkspace);
  EXPECT_TRUE(tc.criteria.empty());
  EXPECT_TRUE(tc.faults.empty());
}

TEST(CaseLoader, EveryKindParses) {
  const auto dir = test_dir();
  write_file(dir / "pass.csv", "t_s,az_deg,el_deg\n0,10,20\n1.5,11,21\n");
  const std::vector<std::pair<std::string, std::string>> kinds = {
      {"points",
       "{kind: points, points: [{az_deg: 0, el_deg: 30, dwell_s: 2}, "
       "{az_deg: 90, el_deg: 60, dwell_s: 3}]}"},
      {"step", "{kind: step, from: {az_deg: 0, el_deg: 40}, to: {az_deg: 0, el_deg: 45}, at_s: 2}"},
      {"sinusoid",
       "{kind: sinusoid, centre: {az_deg: 180, el_deg: 45}, "
       "amplitude_deg: {az: 2, el: 1}, period_s: 10}"},
      {"scan",
       "{kind: scan, start: {az_deg: 350, el_deg: 30}, rate_deg_s: {az: 1, el: 0.5}, "
       "duration_s: 10}"},
      {"pass",
       "{kind: pass, max_elevation_deg: 60, culmination_az_deg: 270, "
       "direction: ascending, culmination_s: 5}"},
      {"ephemeris", "{kind: ephemeris, file: pass.csv}"},
  };
  for (const auto& [kind, yaml] : kinds) {
    SCOPED_TRACE(kind);
    const TestCase tc = load_case(
        write_file(dir / (kind + ".yaml"), std::string(kHeader) + "trajectory: " + yaml + "\n"));
    EXPECT_EQ(trajectory_kind(tc.trajectory), kind);
  }
  const auto pts = std::get<PointsTrajectory>(load_case(dir / "points.yaml").trajectory);
  ASSERT_EQ(pts.points.size(), 2U);
  EXPECT_DOUBLE_EQ(pts.points[1].at.az_deg, 90.0);
  EXPECT_DOUBLE_EQ(pts.points[1].dwell_s, 3.0);
  const auto pass = std::get<PassTrajectory>(load_case(dir / "pass.yaml").trajectory);
  EXPECT_DOUBLE_EQ(pass.altitude_km, 500.0);
  EXPECT_EQ(pass.direction, PassDirection::kAscending);
  EXPECT_DOUBLE_EQ(pass.heading_deg, 0.0);  // west of the site, moving north
  const TestCase eph = load_case(dir / "ephemeris.yaml");
  EXPECT_DOUBLE_EQ(eph.start_s, 0.0);
  const auto& e = std::get<EphemerisTrajectory>(eph.trajectory);
  EXPECT_EQ(e.file, dir / "pass.csv");
  ASSERT_EQ(e.points.size(), 2U);
  EXPECT_DOUBLE_EQ(e.points[1].t_s, 1.5);
  EXPECT_DOUBLE_EQ(e.points[1].el_deg, 21.0);
}

TEST(CaseLoader, PassDirectionsAndHeadings) {
  const auto dir = test_dir();
  const auto pass = [&](const std::string& fields) {
    return std::get<PassTrajectory>(
        load_case(write_file(dir / "case.yaml", std::string(kHeader) +
                                                    "trajectory: {kind: pass, max_elevation_deg: "
                                                    "45, " +
                                                    fields + "}\n"))
            .trajectory);
  };
  const PassTrajectory desc_west = pass("culmination_az_deg: 270, direction: descending");
  EXPECT_DOUBLE_EQ(desc_west.heading_deg, 180.0);
  EXPECT_TRUE(desc_west.time_reversed);
  const PassTrajectory asc_east = pass("culmination_az_deg: 90, direction: ascending");
  EXPECT_DOUBLE_EQ(asc_east.heading_deg, 0.0);
  EXPECT_TRUE(asc_east.time_reversed);
  const PassTrajectory heading = pass("heading_deg: 30");
  EXPECT_DOUBLE_EQ(heading.culmination_az_deg, 300.0);
  EXPECT_FALSE(heading.time_reversed);
  EXPECT_DOUBLE_EQ(heading.culmination_s, 9.5);  // the middle of [start_s, duration_s]
  EXPECT_THAT(load_error(write_file(dir / "bad.yaml",
                                    std::string(kHeader) +
                                        "trajectory: {kind: pass, max_elevation_deg: 45, "
                                        "culmination_az_deg: 0, direction: ascending}\n")),
              HasSubstr("bad.yaml:4: trajectory.culmination_az_deg: a pass culminating due north"));
  EXPECT_THAT(load_error(write_file(dir / "both.yaml",
                                    std::string(kHeader) +
                                        "trajectory: {kind: pass, max_elevation_deg: 45, "
                                        "heading_deg: 0, direction: ascending}\n")),
              HasSubstr("both.yaml:4: trajectory: give exactly one of direction"));
  EXPECT_THAT(
      load_error(write_file(dir / "el.yaml", std::string(kHeader) +
                                                 "trajectory: {kind: pass, max_elevation_deg: 95, "
                                                 "heading_deg: 0}\n")),
      HasSubstr("el.yaml:4: trajectory.max_elevation_deg: expected a number in (0, 90]"));
}

TEST(CaseLoaderErrors, MissingName) {
  const auto dir = test_dir();
  EXPECT_EQ(load_error(write_file(dir / "case.yaml",
                                  "description: x\nduration_s: 5\ntrajectory: {kind: hold}\n")),
            (dir / "case.yaml").string() + ":1: name: missing required field");
}

TEST(CaseLoaderErrors, BadName) {
  const auto dir = test_dir();
  EXPECT_THAT(load_error(write_file(dir / "case.yaml", "name: Bad_Name\n")),
              HasSubstr("case.yaml:1: name: expected a name of [a-z0-9-]+, got \"Bad_Name\""));
}

TEST(CaseLoaderErrors, UnknownKeys) {
  const auto dir = test_dir();
  EXPECT_THAT(load_error(write_file(dir / "top.yaml", std::string(kHeader) + "colour: red\n")),
              HasSubstr("top.yaml:4: colour: unknown key (expected one of: name, description"));
  EXPECT_THAT(
      load_error(write_file(dir / "nested.yaml",
                            std::string(kHeader) +
                                "trajectory:\n  kind: step\n  from: {az_deg: 0, el_deg: 40, "
                                "x: 1}\n  to: {az_deg: 0, el_deg: 45}\n  at_s: 1\n")),
      HasSubstr("nested.yaml:6: trajectory.from.x: unknown key (expected one of: az_deg, el_deg)"));
  EXPECT_THAT(load_error(write_file(dir / "ctl.yaml", std::string(kHeader) +
                                                          "trajectory: {kind: hold}\n"
                                                          "controller: {mode: joint, gain: 2}\n")),
              HasSubstr("ctl.yaml:5: controller.gain: unknown key"));
}

TEST(CaseLoader, CalibrationRun) {
  const auto dir = test_dir();
  const std::string body = std::string(kHeader) + "trajectory: {kind: hold}\n";
  EXPECT_FALSE(load_case(write_file(dir / "plain.yaml", body)).calibration_run());
  const TestCase c = load_case(write_file(dir / "run.yaml", body + "calibration: run\n"));
  EXPECT_TRUE(c.calibration_run());
  EXPECT_EQ(c.calibration_run_line, 5);
  EXPECT_THAT(load_error(write_file(dir / "other.yaml", body + "calibration: yes\n")),
              HasSubstr("other.yaml:5: calibration: expected one of run, got \"yes\""));
  EXPECT_THAT(load_error(write_file(dir / "both.yaml",
                                    body + "controller: {config: {calibration: cal.yaml}}\n"
                                           "calibration: run\n")),
              HasSubstr("both.yaml:6: calibration: controller.config has a calibration file too"));
}

TEST(CaseLoaderErrors, BadKind) {
  const auto dir = test_dir();
  EXPECT_THAT(load_error(write_file(dir / "case.yaml",
                                    std::string(kHeader) + "trajectory:\n  kind: spiral\n")),
              HasSubstr("case.yaml:5: trajectory.kind: expected one of hold, points, step, "
                        "sinusoid, scan, pass, ephemeris, got \"spiral\""));
  EXPECT_THAT(load_error(write_file(dir / "nokind.yaml",
                                    std::string(kHeader) + "trajectory:\n  az_deg: 3\n")),
              HasSubstr("nokind.yaml:5: trajectory.kind: missing required field"));
}

TEST(CaseLoaderErrors, BadNumberNamesTheListItem) {
  const auto dir = test_dir();
  EXPECT_THAT(load_error(write_file(dir / "case.yaml", std::string(kHeader) + R"(trajectory:
  kind: points
  points:
    - {az_deg: 0, el_deg: 30, dwell_s: 2}
    - {az_deg: 0, el_deg: 30, dwell_s: abc}
)")),
              HasSubstr("case.yaml:8: trajectory.points[1].dwell_s: expected a number, got "
                        "\"abc\""));
  EXPECT_THAT(
      load_error(write_file(dir / "empty.yaml",
                            std::string(kHeader) + "trajectory: {kind: points, points: []}\n")),
      HasSubstr("empty.yaml:4: trajectory.points: expected a list of at least 1 point"));
  EXPECT_THAT(load_error(write_file(
                  dir / "az.yaml",
                  std::string(kHeader) + "trajectory: {kind: hold, az_deg: 360, el_deg: 0}\n")),
              HasSubstr("az.yaml:4: trajectory.az_deg: expected an azimuth in [0, 360), got "
                        "\"360\""));
}

TEST(CaseLoaderErrors, BadCsvHeader) {
  const auto dir = test_dir();
  write_file(dir / "pass.csv", "t,az,el\n0,1,2\n");
  const std::string error = load_error(write_file(
      dir / "case.yaml", std::string(kHeader) + "trajectory: {kind: ephemeris, file: pass.csv}\n"));
  EXPECT_THAT(error, HasSubstr((dir / "pass.csv").string() +
                               ":1: expected the header \"t_s,az_deg,el_deg\", got \"t,az,el\""));
  EXPECT_THAT(error, HasSubstr("(the ephemeris of " + (dir / "case.yaml").string() + ":4)"));
}

TEST(CaseLoaderErrors, CsvTimesMustIncrease) {
  const auto dir = test_dir();
  write_file(dir / "pass.csv", "t_s,az_deg,el_deg\n0,1,2\n1,1,2\n1,1,3\n");
  EXPECT_THAT(load_error(write_file(
                  dir / "case.yaml",
                  std::string(kHeader) + "trajectory: {kind: ephemeris, file: pass.csv}\n")),
              HasSubstr((dir / "pass.csv").string() +
                        ":4: t_s: must be strictly increasing, got 1 after 1 (line 3)"));
}

TEST(CaseLoaderErrors, CsvValues) {
  const auto dir = test_dir();
  write_file(dir / "a.csv", "t_s,az_deg,el_deg\n0,1,95\n");
  write_file(dir / "b.csv", "t_s,az_deg,el_deg\n0,x,5\n");
  write_file(dir / "c.csv", "t_s,az_deg,el_deg\n0,1\n");
  const auto err = [&](const std::string& csv) {
    return load_error(
        write_file(dir / "case.yaml",
                   std::string(kHeader) + "trajectory: {kind: ephemeris, file: " + csv + "}\n"));
  };
  EXPECT_THAT(err("a.csv"), HasSubstr("a.csv:2: el_deg: expected [-90, 90], got 95"));
  EXPECT_THAT(err("b.csv"), HasSubstr("b.csv:2: az_deg: expected a number, got \"x\""));
  EXPECT_THAT(err("c.csv"), HasSubstr("c.csv:2: expected 3 comma-separated values"));
  EXPECT_THAT(err("none.csv"), HasSubstr("case.yaml:4: trajectory.file: cannot open \"" +
                                         (dir / "none.csv").string() + "\""));
}

TEST(CaseLoader, EphemerisPathIsRelativeToTheCaseFile) {
  const auto dir = test_dir();
  write_file(dir / "sub" / "data" / "pass.csv", "t_s,az_deg,el_deg\n0,10,20\n");
  write_file(dir / "data" / "pass.csv", "t_s,az_deg,el_deg\n0,99,20\n");  // not this one
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  const TestCase tc =
      load_case(write_file(std::filesystem::path("sub") / "case.yaml",
                           std::string(kHeader) + "trajectory: {kind: ephemeris, file: "
                                                  "data/pass.csv}\n"));
  std::filesystem::current_path(cwd);
  const auto& e = std::get<EphemerisTrajectory>(tc.trajectory);
  EXPECT_EQ(e.file, std::filesystem::path("sub") / "data" / "pass.csv");
  ASSERT_EQ(e.points.size(), 1U);
  EXPECT_DOUBLE_EQ(e.points[0].az_deg, 10.0);
}

TEST(CaseLoaderErrors, StartWithEphemeris) {
  const auto dir = test_dir();
  write_file(dir / "pass.csv", "t_s,az_deg,el_deg\n0,10,20\n");
  EXPECT_THAT(
      load_error(write_file(dir / "case.yaml", std::string(kHeader) +
                                                   "trajectory: {kind: ephemeris, file: pass.csv}\n"
                                                   "start_s: 2\n")),
      HasSubstr("case.yaml:5: start_s: not used with an ephemeris"));
}

TEST(CaseLoaderErrors, BadCriterion) {
  const auto dir = test_dir();
  const std::string base = std::string(kHeader) + "trajectory: {kind: hold}\ncriteria:\n";
  EXPECT_THAT(load_error(write_file(dir / "metric.yaml",
                                    base + "  - {metric: pointing_error_rms_deg, max: 1}\n"
                                           "  - {metric: pointing_accuracy, max: 1}\n")),
              HasSubstr("metric.yaml:7: criteria[1].metric: expected a metric (one of "
                        "pointing_error_rms_deg, "));
  EXPECT_THAT(load_error(write_file(dir / "both.yaml",
                                    base + "  - {metric: settle_time_s, max: 1, min: 0}\n")),
              HasSubstr("both.yaml:6: criteria[0]: give one of max and min, not both"));
  EXPECT_THAT(load_error(write_file(dir / "window.yaml",
                                    base + "  - {metric: settle_time_s, max: 1, window: "
                                           "{from_s: 5, to_s: 30}}\n")),
              HasSubstr("window.yaml:6: criteria[0].window.to_s: expected a number in [0, 20]"));
}

TEST(CaseLoaderErrors, PlantAndFaults) {
  const auto dir = test_dir();
  const std::string base = std::string(kHeader) + "trajectory: {kind: hold}\n";
  EXPECT_THAT(load_error(write_file(dir / "profile.yaml", base + "plant:\n  profile: new\n")),
              HasSubstr("profile.yaml:6: plant.profile: expected one of ideal, typical, worn, "
                        "misassembled, got \"new\""));
  EXPECT_THAT(load_error(write_file(dir / "seed.yaml", base + "plant: {seed: 1.5}\n")),
              HasSubstr("seed.yaml:5: plant.seed: expected an integer"));
  EXPECT_THAT(load_error(write_file(dir / "fault.yaml",
                                    base + "faults:\n  - {at_s: 1, target: drive1, kind: stop}\n"
                                           "  - {at_s: 2, kind: stop}\n")),
              HasSubstr("fault.yaml:7: faults[1].target: missing required field"));
  EXPECT_THAT(load_error(write_file(dir / "at.yaml",
                                    base + "faults:\n  - {at_s: -1, target: drive1, kind: x}\n")),
              HasSubstr("at.yaml:6: faults[0].at_s: expected a number >= 0, got \"-1\""));
}

TEST(FindCases, DirectoriesAreSortedAndMissingPathsNamed) {
  const auto dir = test_dir();
  write_file(dir / "b.yaml", "");
  write_file(dir / "a" / "z.yaml", "");
  write_file(dir / "a" / "notes.txt", "");
  write_file(dir / "c.yaml", "");
  const auto found = find_cases({(dir / "c.yaml").string(), dir.string()});
  EXPECT_EQ(found, (std::vector<std::filesystem::path>{dir / "c.yaml", dir / "a" / "z.yaml",
                                                       dir / "b.yaml", dir / "c.yaml"}));
  try {
    find_cases({(dir / "nope").string()});
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "nope").string() + ": no such file or directory");
  }
}

TEST(CaseLoader, BusAndControllerFaultsAreTheBenchsOwn) {
  const auto dir = test_dir();
  const auto path = write_file(dir / "case.yaml", std::string(kHeader) + R"(trajectory: {kind: hold}
faults:
  - {at_s: 1, target: encoder_2, kind: dropout, duration_s: 0.5}
  - {at_s: 2, duration_s: 3, target: bus, kind: frame_loss, probability: 0.01, id: 0x181, seed: 9}
  - {at_s: 3, target: bus, kind: frame_delay, delay_ms: 2.5, id: 0x180, mask: 0x7F0}
  - {at_s: 4, target: controller, kind: crash, restart_after_s: 0.5}
)");
  const TestCase tc = load_case(path);
  ASSERT_EQ(tc.faults.size(), 4u);
  EXPECT_EQ(tc.faults[0].site, FaultSite::kPlant);
  EXPECT_EQ(tc.faults[0].duration_s, 0.5);
  const Fault& loss = tc.faults[1];
  EXPECT_EQ(loss.site, FaultSite::kBus);
  EXPECT_DOUBLE_EQ(loss.probability, 0.01);
  EXPECT_EQ(loss.filter_id, 0x181u);
  EXPECT_EQ(loss.filter_mask, 0x7FFu);
  EXPECT_EQ(loss.seed, 9u);
  EXPECT_EQ(loss.duration_s, 3.0);
  EXPECT_EQ(tc.faults[2].filter_mask, 0x7F0u);
  EXPECT_DOUBLE_EQ(tc.faults[2].delay_ms, 2.5);
  EXPECT_EQ(tc.faults[3].site, FaultSite::kController);
  EXPECT_EQ(tc.faults[3].restart_after_s, 0.5);
}

TEST(CaseLoader, BadBenchFaultsNameTheirLineAndField) {
  const auto dir = test_dir();
  const auto error = [&](const std::string& fault) {
    return load_error(write_file(
        dir / "case.yaml",
        std::string(kHeader) + "trajectory: {kind: hold}\nfaults:\n  - " + fault + "\n"));
  };
  EXPECT_THAT(error("{at_s: 1, target: bus, kind: frame_loss, probability: 1.5}"),
              HasSubstr("case.yaml:6: faults[0].probability"));
  EXPECT_THAT(error("{at_s: 1, target: bus, kind: babble}"), HasSubstr("frame_loss, frame_delay"));
  EXPECT_THAT(error("{at_s: 1, target: bus, kind: frame_loss, delay_ms: 3}"),
              HasSubstr("only for kind frame_delay"));
  EXPECT_THAT(error("{at_s: 1, target: bus, kind: frame_loss, id: 0x800}"), HasSubstr("id"));
  EXPECT_THAT(error("{at_s: 1, target: controller, kind: hang}"), HasSubstr("crash"));
  EXPECT_THAT(error("{at_s: 1, target: controller, kind: crash, extra: 1}"), HasSubstr("extra"));
}

TEST(CaseLoader, ComparisonCriteriaNameTheOtherCase) {
  const auto dir = test_dir();
  const auto path = write_file(dir / "case.yaml", std::string(kHeader) + R"(trajectory: {kind: hold}
criteria:
  - {metric: pointing_error_rms_deg, max: 0.1}
  - {metric: pointing_error_rms_deg, against: joint-run, max_ratio: 0.2, window: {from_s: 5}}
)");
  const TestCase tc = load_case(path);
  ASSERT_EQ(tc.criteria.size(), 1u);
  ASSERT_EQ(tc.comparisons.size(), 1u);
  EXPECT_EQ(tc.comparisons[0].against, "joint-run");
  EXPECT_EQ(tc.comparisons[0].bound, Criterion::Bound::kMax);
  EXPECT_DOUBLE_EQ(tc.comparisons[0].ratio, 0.2);
  EXPECT_DOUBLE_EQ(tc.comparisons[0].window->from_s, 5.0);
  const auto bad = [&](const std::string& criterion) {
    return load_error(write_file(
        dir / "bad.yaml",
        std::string(kHeader) + "trajectory: {kind: hold}\ncriteria:\n  - " + criterion + "\n"));
  };
  EXPECT_THAT(bad("{metric: pointing_error_rms_deg, against: other, max: 0.2}"),
              HasSubstr("bad.yaml:6: criteria[0].max: unknown key"));
  EXPECT_THAT(bad("{metric: pointing_error_rms_deg, against: other}"),
              HasSubstr("exactly one of max_ratio and min_ratio"));
  EXPECT_THAT(bad("{metric: pointing_error_rms_deg, against: a-case, max_ratio: 0.2}"),
              HasSubstr("cannot compare with itself"));
  EXPECT_THAT(bad("{metric: pointing_error_rms_deg, against: other, max_ratio: -1}"),
              HasSubstr("max_ratio"));
}

TEST(CaseLoader, LoadPlacementAndOsRatiosForRealTimeCases) {
  const auto dir = test_dir();
  const auto path = write_file(dir / "case.yaml", std::string(kHeader) + R"(time: realtime
trajectory: {kind: hold}
load: {cpus: [0, 1], cpu_workers: 2, cpu_load_percent: 80, memory_workers: 1, memory_bytes: 64M,
       cache_workers: 1, bus_load: 0.7, bus_flood_id: 0x7F5, dds_rate_hz: 500, dds_bytes: 1024}
placement:
  controller: {cpus: [1], priority: 80}
  plant: {cpus: [0]}
  lock_memory: false
os_floor: false
criteria:
  - {metric: wake_latency_p99_us, max_ratio_to_os: 1.5}
  - {metric: sync_jitter_max_us, max: 9000, max_ratio_to_os: 3}
)");
  const TestCase tc = load_case(path);
  EXPECT_EQ(tc.load.cpus, (std::vector<int>{0, 1}));
  EXPECT_EQ(tc.load.cpu_workers, 2);
  EXPECT_EQ(tc.load.cpu_load_percent, 80);
  EXPECT_EQ(tc.load.memory_bytes, "64M");
  EXPECT_DOUBLE_EQ(tc.load.bus_load, 0.7);
  EXPECT_EQ(tc.load.bus_flood_id, 0x7F5u);
  EXPECT_DOUBLE_EQ(tc.load.dds_rate_hz, 500);
  ASSERT_TRUE(tc.placement.controller);
  EXPECT_EQ(tc.placement.controller->priority, 80);
  EXPECT_EQ(tc.placement.plant->cpus, std::vector<int>{0});
  EXPECT_EQ(tc.placement.plant->priority, 0);
  EXPECT_FALSE(tc.placement.bus);
  EXPECT_FALSE(tc.placement.lock_memory);
  EXPECT_FALSE(tc.os_floor);
  ASSERT_EQ(tc.criteria.size(), 2u);
  EXPECT_EQ(tc.criteria[0].bound, Criterion::Bound::kNone);
  EXPECT_EQ(tc.criteria[0].max_ratio_to_os, 1.5);
  EXPECT_EQ(tc.criteria[1].bound, Criterion::Bound::kMax);
  EXPECT_EQ(tc.criteria[1].max_ratio_to_os, 3.0);
  EXPECT_EQ(os_counterpart("wake_latency_p99_us"), "os_latency_p99_us");
  EXPECT_EQ(os_counterpart("sync_jitter_p999_us"), "os_latency_p999_us");
  EXPECT_EQ(os_counterpart("compute_max_us"), "os_latency_max_us");
  EXPECT_EQ(os_counterpart("pointing_error_max_deg"), "");
  EXPECT_EQ(os_counterpart("os_latency_p99_us"), "");
}

TEST(CaseLoader, LoadAndPlacementErrors) {
  const auto dir = test_dir();
  const auto error = [&](const std::string& body) {
    return load_error(write_file(dir / "case.yaml", std::string(kHeader) + body));
  };
  EXPECT_THAT(error("trajectory: {kind: hold}\nload: {cpu_workers: 1}\n"),
              HasSubstr("only for real-time cases"));
  EXPECT_THAT(error("time: realtime\ntrajectory: {kind: hold}\nload: {bus_load: 0.99}\n"),
              HasSubstr("load.bus_load"));
  EXPECT_THAT(error("time: realtime\ntrajectory: {kind: hold}\nload: {memory_bytes: lots}\n"),
              HasSubstr("a size like 256M"));
  EXPECT_THAT(
      error("time: realtime\ntrajectory: {kind: hold}\nplacement: {controller: {priority: 120}}\n"),
      HasSubstr("placement.controller.priority"));
  EXPECT_THAT(error("time: realtime\ntrajectory: {kind: hold}\nplacement: {robot: {}}\n"),
              HasSubstr("unknown key"));
  EXPECT_THAT(error("trajectory: {kind: hold}\ncriteria:\n  - {metric: pointing_error_max_deg, "
                    "max_ratio_to_os: 2}\n"),
              HasSubstr("no OS-floor counterpart"));
  EXPECT_THAT(error("trajectory: {kind: hold}\ncriteria:\n  - {metric: telemetry_lost}\n"),
              HasSubstr("give max, min or max_ratio_to_os"));
}

}  // namespace
// Metrics of real time only are an error in a virtual case, with the reason; a real-time case
// may bound them. needs_real_time says why a case cannot run in virtual time.
TEST(CaseLoaderErrors, RealTimeOnlyMetricsInAVirtualCase) {
  const auto dir = test_dir();
  const auto error = [&](const std::string& body) {
    return load_error(write_file(dir / "case.yaml", std::string(kHeader) + body));
  };
  EXPECT_THAT(error("trajectory: {kind: hold}\ncriteria:\n  - {metric: telemetry_lost, max: 0}\n"
                    "  - {metric: deadline_misses, max: 0}\n"),
              HasSubstr("case.yaml:7: criteria[1].metric: deadline_misses is for real-time cases "
                        "(time: realtime): in virtual time the clock waits for the controller"));
  EXPECT_THAT(error("trajectory: {kind: hold}\ncriteria:\n  - {metric: wake_latency_p99_us, max: "
                    "100}\n"),
              HasSubstr("wake_latency_p99_us is for real-time cases"));
  EXPECT_THAT(error("trajectory: {kind: hold}\ncriteria:\n  - {metric: compute_p99_us, "
                    "max_ratio_to_os: 2}\n"),
              HasSubstr("max_ratio_to_os is for real-time cases"));
  EXPECT_EQ(error("trajectory: {kind: hold}\ncriteria:\n  - {metric: compute_p99_us, max: 500}\n"),
            "no error");
  EXPECT_EQ(error("time: realtime\ntrajectory: {kind: hold}\ncriteria:\n  - {metric: "
                  "deadline_misses, max: 0}\n"),
            "no error");
}

TEST(CaseLoader, NeedsRealTimeSaysWhy) {
  const auto dir = test_dir();
  const auto needs = [&](const std::string& body) {
    return needs_real_time(load_case(write_file(dir / "case.yaml", std::string(kHeader) + body)));
  };
  EXPECT_EQ(needs("time: realtime\ntrajectory: {kind: hold}\n"), "");
  EXPECT_EQ(needs("time: realtime\ntrajectory: {kind: hold}\nload: {cpu_workers: 1}\n"),
            "it declares a load");
  EXPECT_EQ(
      needs("time: realtime\ntrajectory: {kind: hold}\nplacement: {controller: {cpus: [1]}}\n"),
      "it declares a placement");
  EXPECT_EQ(needs("time: realtime\ntrajectory: {kind: hold}\ncriteria:\n  - {metric: "
                  "deadline_misses, max: 0}\n"),
            "its criterion on deadline_misses needs real time");
  EXPECT_EQ(needs("time: realtime\ntrajectory: {kind: hold}\ncriteria:\n  - {metric: "
                  "sync_jitter_p99_us, max_ratio_to_os: 3}\n"),
            "its criterion on sync_jitter_p99_us compares with the OS floor");
}

TEST(CaseLoader, MonteCarloDrawsAndStatistics) {
  const auto dir = test_dir();
  const TestCase tc = load_case(write_file(
      dir / "mc.yaml", std::string(kHeader) +
                           "trajectory: {kind: hold}\nmonte_carlo: {draws: 20, seed: 1000}\n"
                           "plant: {profile: typical}\ncriteria:\n"
                           "  - {metric: pointing_error_rms_deg, max: 0.05, over_draws: p95}\n"
                           "  - {metric: fault_latches, max: 0}\n"));
  ASSERT_TRUE(tc.monte_carlo.has_value());
  EXPECT_EQ(tc.monte_carlo->draws, 20);
  EXPECT_EQ(tc.monte_carlo->seed, 1000);
  ASSERT_EQ(tc.criteria.size(), 2u);
  EXPECT_EQ(tc.criteria[0].over_draws, OverDraws::kP95);
  EXPECT_EQ(tc.criteria[1].over_draws, OverDraws::kWorst);
}

TEST(CaseLoaderErrors, MonteCarlo) {
  const auto dir = test_dir();
  const auto error = [&](const std::string& body) {
    return load_error(write_file(dir / "case.yaml", std::string(kHeader) + body));
  };
  EXPECT_THAT(error("trajectory: {kind: hold}\nmonte_carlo: {draws: 0, seed: 1}\n"),
              HasSubstr("case.yaml:5: monte_carlo.draws: expected an integer in [1, 1000]"));
  EXPECT_THAT(error("trajectory: {kind: hold}\nmonte_carlo: {draws: 2}\n"),
              HasSubstr("case.yaml:5: monte_carlo.seed: missing required field"));
  EXPECT_THAT(error("trajectory: {kind: hold}\nplant: {seed: 3}\nmonte_carlo: {draws: 2, seed: "
                    "1}\n"),
              HasSubstr("case.yaml:6: monte_carlo.seed: plant.seed is given too"));
  EXPECT_THAT(error("time: realtime\ntrajectory: {kind: hold}\nmonte_carlo: {draws: 2, seed: "
                    "1}\n"),
              HasSubstr("monte_carlo: a Monte Carlo case runs in virtual time"));
  EXPECT_THAT(error("trajectory: {kind: hold}\ncriteria:\n  - {metric: fault_latches, max: 0, "
                    "over_draws: p95}\n"),
              HasSubstr("case.yaml:6: criteria.over_draws: only in a Monte Carlo case"));
  EXPECT_THAT(error("trajectory: {kind: hold}\nmonte_carlo: {draws: 2, seed: 1}\ncriteria:\n"
                    "  - {metric: fault_latches, max: 0, over_draws: p90}\n"),
              HasSubstr("case.yaml:7: criteria[0].over_draws: expected one of max, p95, mean, "
                        "min"));
}

}  // namespace zenith::bench
