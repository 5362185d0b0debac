// The `faults:` section: every kind parses with its parameter; mistakes name line and field.
#include "plant/faults/fault_file.hpp"

#include <gtest/gtest.h>

using namespace zenith::plant;
using zenith::config::ConfigError;
using zenith::config::YamlReader;

namespace {

std::vector<FaultSpec> parse(const std::string& text) {
  const YamlReader r("plant.yaml");
  const auto root = zenith::config::load_yaml_text(text, "plant.yaml");
  return parse_faults_node(r, root["faults"], {1, "faults"});
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(FaultFile, ParsesEveryField) {
  const auto f = parse(
      "faults:\n"
      "  - {at_s: 2.0, duration_s: 0.5, target: encoder_2, kind: dropout}\n"
      "  - {at_s: 3, target: drive_1, kind: drive_fault, emcy_code: 0x7121}\n"
      "  - {at_s: 4, kind: wind_gust, speed_m_s: 15}\n"
      "  - {at_s: 5, target: encoder_3, kind: jump, offset_counts: -40}\n");
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0].kind, FaultKind::kDropout);
  EXPECT_EQ(f[0].target, (FaultTarget{TargetType::kEncoder, 1}));
  EXPECT_EQ(f[0].start_ns, 2'000'000'000);
  EXPECT_EQ(f[0].end_ns, 2'500'000'000);
  EXPECT_EQ(f[0].source_line, 2);
  EXPECT_EQ(f[1].value, 0x7121);
  EXPECT_EQ(f[1].end_ns, kNever);
  EXPECT_EQ(f[2].target.type, TargetType::kMechanism);
  EXPECT_EQ(f[2].value, 15.0);
  EXPECT_EQ(f[3].value, -40.0);
}

TEST(FaultFile, DefaultsApplyWhereTheParameterIsOptional) {
  const auto f = parse("faults:\n  - {at_s: 1, target: drive_2, kind: drive_fault}\n");
  EXPECT_EQ(f[0].value, 0x2310);
}

TEST(FaultFile, ErrorsNameLineAndField) {
  EXPECT_EQ(error_of("faults:\n  - {at_s: 1, target: encoder_1, kind: wobble}\n"),
            "plant.yaml:2: faults[0].kind: expected a fault kind (stuck, dropout, noise_burst, "
            "jump, added_latency, heartbeat_stop, drive_fault, stall, following_error, jam, "
            "wind_gust, bus_drop, bus_delay, bus_corrupt, rain_fade, blockage, interference, "
            "receiver_unlock), got \"wobble\"");
  EXPECT_EQ(error_of("faults:\n  - {at_s: 1, target: drive_1, kind: dropout}\n"),
            "plant.yaml:2: faults[0].target: a dropout fault cannot apply to drive_1");
  EXPECT_EQ(error_of("faults:\n  - {at_s: 1, kind: noise_burst, target: encoder_1}\n"),
            "plant.yaml:2: faults[0]: missing key 'sigma_counts' for a noise_burst fault");
  EXPECT_EQ(error_of("faults:\n  - at_s: 1\n    target: encoder_1\n    kind: dropout\n"
                     "    sigma_counts: 3\n"),
            "plant.yaml:5: faults[0].sigma_counts: unknown key (expected one of: at_s, "
            "duration_s, target, kind)");
  EXPECT_EQ(error_of("faults:\n  - {at_s: -1, target: encoder_1, kind: dropout}\n"),
            "plant.yaml:2: faults[0].at_s: expected a number in [0, 1000000], got \"-1\"");
  EXPECT_EQ(error_of("faults:\n  - {target: encoder_9, kind: dropout, at_s: 1}\n"),
            "plant.yaml:2: faults[0].target: expected encoder_1..3, drive_1..3, leg_1..3, "
            "mechanism or receiver, got \"encoder_9\"");
}

TEST(FaultFile, ReceiverFaultsTakeTheirParameters) {
  const auto f = parse(
      "faults:\n"
      "  - {at_s: 10, duration_s: 30, target: receiver, kind: rain_fade, depth_db: 8, ramp_s: 5}\n"
      "  - {at_s: 11, target: receiver, kind: rain_fade, depth_db: 3}\n"
      "  - {at_s: 12, target: receiver, kind: blockage, depth_db: 25}\n"
      "  - {at_s: 13, target: receiver, kind: interference, level_db: -6}\n"
      "  - {at_s: 14, target: receiver, kind: receiver_unlock}\n");
  ASSERT_EQ(f.size(), 5u);
  EXPECT_EQ(f[0].kind, FaultKind::kRainFade);
  EXPECT_EQ(f[0].target.type, TargetType::kReceiver);
  EXPECT_EQ(f[0].value, 8.0);
  EXPECT_EQ(f[0].value2, 5.0);
  EXPECT_EQ(f[1].value2, 0.0) << "no ramp: a step";
  EXPECT_EQ(f[2].kind, FaultKind::kBlockage);
  EXPECT_EQ(f[2].value, 25.0);
  EXPECT_EQ(f[3].kind, FaultKind::kInterference);
  EXPECT_EQ(f[3].value, -6.0);
  EXPECT_EQ(f[4].kind, FaultKind::kReceiverUnlock);
}

TEST(FaultFile, ReceiverFaultMistakesNameLineAndField) {
  EXPECT_EQ(error_of("faults:\n  - {at_s: 1, target: encoder_1, kind: blockage, depth_db: 3}\n"),
            "plant.yaml:2: faults[0].target: a blockage fault cannot apply to encoder_1");
  EXPECT_EQ(error_of("faults:\n  - {at_s: 1, target: receiver, kind: dropout}\n"),
            "plant.yaml:2: faults[0].target: a dropout fault cannot apply to receiver");
  EXPECT_EQ(error_of("faults:\n  - {at_s: 1, target: receiver, kind: rain_fade}\n"),
            "plant.yaml:2: faults[0]: missing key 'depth_db' for a rain_fade fault");
  EXPECT_EQ(error_of("faults:\n  - {at_s: 1, target: receiver, kind: rain_fade, depth_db: 3, "
                     "ramp_s: -2}\n"),
            "plant.yaml:2: faults[0].ramp_s: expected a number in [0, 3600], got \"-2\"");
  EXPECT_EQ(
      error_of("faults:\n  - {at_s: 1, target: receiver, kind: blockage, depth_db: 3, "
               "ramp_s: 2}\n"),
      "plant.yaml:2: faults[0].ramp_s: unknown key (expected one of: at_s, duration_s, target, "
      "kind, depth_db)");
}
