// zenith-acu's YAML configuration: every section parses with its units converted, the example
// file is the defaults, and every error names the file, the line and the field.
#include "controller/config/acu_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "controller/tracking/tracking_params.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::ctl {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kTol = 1e-12;

AcuConfig parse(const std::string& text) { return parse_acu_config_string(text, "acu.yaml"); }

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

double deg(double d) { return deg_to_rad(d); }

// Doubles to a relative 1e-12 (degrees written in the file round-trip to radians within an ulp
// or two).
void expect_near(double x, double y, const char* what) {
  EXPECT_NEAR(x, y, kTol * std::max(1.0, std::abs(y))) << what;
}

void expect_same_canopen(const canopen::MasterConfig& ca, const canopen::MasterConfig& cb) {
  EXPECT_EQ(ca.can.nodes.drive_nodes, cb.can.nodes.drive_nodes);
  EXPECT_EQ(ca.can.nodes.encoder_nodes, cb.can.nodes.encoder_nodes);
  for (int i = 0; i < can::kLegCount; ++i) {
    EXPECT_EQ(ca.can.encoders[i].counts_per_rev, cb.can.encoders[i].counts_per_rev);
    EXPECT_EQ(ca.can.encoders[i].zero_offset_counts, cb.can.encoders[i].zero_offset_counts);
    EXPECT_EQ(ca.can.encoders[i].range, cb.can.encoders[i].range);
  }
  EXPECT_EQ(ca.can.drive.pu_per_rev, cb.can.drive.pu_per_rev);
  const auto& sa = ca.startup;
  const auto& sb = cb.startup;
  EXPECT_EQ(sa.sdo.response_timeout_ns, sb.sdo.response_timeout_ns);
  EXPECT_EQ(sa.sdo.retries, sb.sdo.retries);
  EXPECT_EQ(sa.boot_timeout_ns, sb.boot_timeout_ns);
  EXPECT_EQ(sa.operational_timeout_ns, sb.operational_timeout_ns);
  EXPECT_EQ(sa.max_boot_ups_per_node, sb.max_boot_ups_per_node);
  EXPECT_EQ(sa.heartbeat_producer_ms, sb.heartbeat_producer_ms);
  EXPECT_EQ(sa.heartbeat_timeout_factor, sb.heartbeat_timeout_factor);
  EXPECT_EQ(sa.encoder_cyclic_timer_ms, sb.encoder_cyclic_timer_ms);
  EXPECT_EQ(sa.encoder_transmission_type, sb.encoder_transmission_type);
  EXPECT_EQ(sa.following_error_window_pu, sb.following_error_window_pu);
  EXPECT_EQ(sa.following_error_timeout_ms, sb.following_error_timeout_ms);
  EXPECT_EQ(sa.rpdo_timeout_ms, sb.rpdo_timeout_ms);
  EXPECT_EQ(sa.mode_display_reads, sb.mode_display_reads);
  EXPECT_EQ(sa.mode_display_reread_ns, sb.mode_display_reread_ns);
  EXPECT_EQ(ca.cycle.produce_sync, cb.cycle.produce_sync);
  EXPECT_EQ(ca.cycle.sync_counter_overflow, cb.cycle.sync_counter_overflow);
  EXPECT_EQ(ca.cycle.pdo_missing_limit_cycles, cb.cycle.pdo_missing_limit_cycles);
  EXPECT_EQ(ca.drive.state_timeout_ns, cb.drive.state_timeout_ns);
  EXPECT_EQ(ca.drive.quick_stop_wait_ns, cb.drive.quick_stop_wait_ns);
  EXPECT_EQ(ca.drive.disable_timeout_ns, cb.drive.disable_timeout_ns);
  EXPECT_EQ(ca.drive.fault_reset_attempts, cb.drive.fault_reset_attempts);
  EXPECT_EQ(ca.drive.max_target_step_pu, cb.drive.max_target_step_pu);
  EXPECT_EQ(ca.shutdown.standstill_velocity_pu_s, cb.shutdown.standstill_velocity_pu_s);
  EXPECT_EQ(ca.shutdown.standstill_timeout_ns, cb.shutdown.standstill_timeout_ns);
  EXPECT_EQ(ca.shutdown.disable_timeout_ns, cb.shutdown.disable_timeout_ns);
  EXPECT_EQ(ca.node_fault_reaction, cb.node_fault_reaction);
}

void expect_same_control(const ControlConfig& ka, const ControlConfig& kb) {
  expect_near(ka.geometry.hinge_radius_m, kb.geometry.hinge_radius_m, "geometry.hinge_radius_m");
  expect_near(ka.geometry.link_length_m, kb.geometry.link_length_m, "geometry.link_length_m");
  expect_near(ka.geometry.platform_separation_m, kb.geometry.platform_separation_m, "geometry.H");
  expect_near(ka.workspace.min_elevation_rad, kb.workspace.min_elevation_rad, "min_elevation");
  expect_near(ka.workspace.min_leg_transmission, kb.workspace.min_leg_transmission, "transmission");
  expect_near(ka.workspace.min_middle_radius_m, kb.workspace.min_middle_radius_m, "middle_radius");
  expect_near(ka.workspace.max_condition, kb.workspace.max_condition, "max_condition");
  expect_near(ka.workspace.min_forward_rcond, kb.workspace.min_forward_rcond, "forward_rcond");
  expect_near(ka.alignment.heading_rad, kb.alignment.heading_rad, "heading");
  expect_near(ka.alignment.tilt_about_x_rad, kb.alignment.tilt_about_x_rad, "tilt_x");
  expect_near(ka.alignment.tilt_about_y_rad, kb.alignment.tilt_about_y_rad, "tilt_y");
  expect_near(ka.joints.min_rad, kb.joints.min_rad, "joints.min");
  expect_near(ka.joints.max_rad, kb.joints.max_rad, "joints.max");
  expect_near(ka.joints.max_rate_rad_s, kb.joints.max_rate_rad_s, "joints.rate");
  expect_near(ka.joints.max_accel_rad_s2, kb.joints.max_accel_rad_s2, "joints.accel");
  expect_near(ka.slew.max_rate_rad_s, kb.slew.max_rate_rad_s, "slew.rate");
  expect_near(ka.slew.max_accel_rad_s2, kb.slew.max_accel_rad_s2, "slew.accel");
  expect_near(ka.track.max_rate_rad_s, kb.track.max_rate_rad_s, "track.rate");
  expect_near(ka.track.max_accel_rad_s2, kb.track.max_accel_rad_s2, "track.accel");
  expect_near(ka.gains.kp, kb.gains.kp, "kp");
  expect_near(ka.gains.ki_1_s, kb.gains.ki_1_s, "ki");
  expect_near(ka.gains.rest_deadzone_rad, kb.gains.rest_deadzone_rad, "deadzone");
  expect_near(ka.gains.deadzone_fade_rate_rad_s, kb.gains.deadzone_fade_rate_rad_s, "fade");
  expect_near(ka.gains.rest_filter_s, kb.gains.rest_filter_s, "rest_filter");
  expect_near(ka.gains.integrator_limit_rad, kb.gains.integrator_limit_rad, "integrator_limit");
  expect_near(ka.gains.integrator_leak_1_s, kb.gains.integrator_leak_1_s, "leak");
  expect_near(ka.gains.velocity_feedforward_s, kb.gains.velocity_feedforward_s, "vff");
  expect_near(ka.gains.accel_feedforward_s2, kb.gains.accel_feedforward_s2, "aff");
  expect_near(ka.stow_mount.az_rad, kb.stow_mount.az_rad, "stow.az");
  expect_near(ka.stow_mount.el_rad, kb.stow_mount.el_rad, "stow.el");
  EXPECT_EQ(ka.cycle_ns, kb.cycle_ns);
  EXPECT_EQ(ka.target_lead_ns, kb.target_lead_ns);
  EXPECT_EQ(ka.beta_latency_ns, kb.beta_latency_ns);
  EXPECT_EQ(ka.max_beta_age_ns, kb.max_beta_age_ns);
  expect_near(ka.max_plausible_error_rad, kb.max_plausible_error_rad, "max_plausible_error");
  expect_near(ka.mode_transfer_time_s, kb.mode_transfer_time_s, "mode_transfer_time");
  EXPECT_EQ(ka.max_track_points, kb.max_track_points);
}

void expect_same_supervision(const SupervisionConfig& va, const SupervisionConfig& vb) {
  EXPECT_EQ(va.encoder_missing_hold_cycles, vb.encoder_missing_hold_cycles);
  EXPECT_EQ(va.encoder_missing_quick_stop_cycles, vb.encoder_missing_quick_stop_cycles);
  expect_near(va.beta_alpha_threshold_rad, vb.beta_alpha_threshold_rad, "beta_alpha_threshold");
  EXPECT_EQ(va.beta_alpha_debounce_cycles, vb.beta_alpha_debounce_cycles);
  expect_near(va.following_error_threshold_rad, vb.following_error_threshold_rad,
              "following_error");
  EXPECT_EQ(va.following_error_debounce_cycles, vb.following_error_debounce_cycles);
  EXPECT_EQ(va.command_limited_cycles, vb.command_limited_cycles);
}

void expect_same_loop(const LoopConfig& la, const LoopConfig& lb) {
  EXPECT_EQ(la.cycle_ns, lb.cycle_ns);
  EXPECT_EQ(la.input_window_ns, lb.input_window_ns);
  EXPECT_EQ(la.rt_priority, lb.rt_priority);
  EXPECT_EQ(la.cpus, lb.cpus);
  EXPECT_EQ(la.lock_memory, lb.lock_memory);
  EXPECT_EQ(la.enable_on_start, lb.enable_on_start);
  EXPECT_EQ(la.initial_mode, lb.initial_mode);
  EXPECT_EQ(la.shutdown_timeout_ns, lb.shutdown_timeout_ns);
  EXPECT_EQ(la.telemetry_ring_samples, lb.telemetry_ring_samples);
}

// Every key of the table, through it.
void expect_same_tracking(const tracking::TrackingConfig& ta, const tracking::TrackingConfig& tb) {
  EXPECT_EQ(ta.mode, tb.mode);
  for (const auto& p : tracking::params::tracking_params()) {
    expect_near(p.stored(ta), p.stored(tb), std::string(p.key).c_str());
  }
}

// Every field, section by section.
void expect_same(const AcuConfig& a, const AcuConfig& b) {
  expect_same_canopen(a.canopen, b.canopen);
  expect_same_control(a.control, b.control);
  expect_same_tracking(a.tracking, b.tracking);
  expect_same_supervision(a.supervision, b.supervision);
  expect_same_loop(a.loop, b.loop);
}

// ---- defaults and the example ----

TEST(AcuConfig, DefaultsValidate) {
  EXPECT_EQ(validate(default_acu_config()), "");
  EXPECT_EQ(default_acu_config().source, "<defaults>");
}

TEST(AcuConfig, EmptyFileIsTheDefaults) {
  const AcuConfig c = parse("");
  EXPECT_EQ(c.source, "acu.yaml");
  expect_same(c, default_acu_config());
  expect_same(parse("canopen:\ncontrol: {}\nloop:\n"), default_acu_config());
}

TEST(AcuConfig, ExampleFileIsTheDefaults) {
  const AcuConfig c = load_acu_config(ZENITH_ACU_EXAMPLE);
  EXPECT_EQ(c.source, ZENITH_ACU_EXAMPLE);
  expect_same(c, default_acu_config());
  // A few exactly, so that a tolerance can't hide a unit slip.
  EXPECT_EQ(c.canopen.can.nodes.encoder_nodes[2], 0x13);
  EXPECT_EQ(c.canopen.startup.boot_timeout_ns, 2'000'000'000);
  EXPECT_EQ(c.control.beta_latency_ns, 600'000);
  EXPECT_EQ(c.control.joints.max_rad, deg_to_rad(65.0));
  EXPECT_EQ(c.loop.input_window_ns, 3'000'000);
  EXPECT_EQ(c.loop.shutdown_timeout_ns, 5'000'000'000);
}

// ---- every section, with its units ----

TEST(AcuConfig, CanopenSection) {
  const AcuConfig c = parse(R"(canopen:
  nodes: {drives: [4, 5, 6], encoders: [0x31, 0x32, 0x33]}
  encoders:
    - {counts_per_rev: 4096, zero_offset_counts: 100}
    - {counts_per_rev: 131072, zero_offset_counts: 0x10000, range: zero_to_two_pi}
    - {}
  drive: {pu_per_rev: 4096}
  startup:
    sdo: {response_timeout_ms: 50, retries: 0}
    boot_timeout_ms: 1500
    operational_timeout_ms: 0.5
    max_boot_ups_per_node: 7
    heartbeat_producer_ms: 20
    heartbeat_timeout_factor: 4
    encoder_cyclic_timer_ms: 5
    encoder_transmission_type: 1
    following_error_window_pu: 0xFFFFFFFF
    following_error_timeout_ms: 0
    rpdo_timeout_ms: 30
    mode_display_reads: 2
    mode_display_reread_ms: 0
  cycle: {sync_counter_overflow: 0, pdo_missing_limit_cycles: 0}
  drive_commander:
    state_timeout_ms: 250
    quick_stop_wait_ms: 0
    disable_timeout_ms: 750
    fault_reset_attempts: 1
    max_target_step_pu: 65536
  shutdown: {standstill_velocity_pu_s: 0, standstill_timeout_ms: 100, disable_timeout_ms: 200}
  node_fault_reaction: report_only
)");
  const auto& m = c.canopen;
  EXPECT_EQ(m.can.nodes.drive_nodes, (std::array<std::uint8_t, 3>{4, 5, 6}));
  EXPECT_EQ(m.can.nodes.encoder_nodes, (std::array<std::uint8_t, 3>{0x31, 0x32, 0x33}));
  EXPECT_EQ(m.can.encoders[0].counts_per_rev, 4096u);
  EXPECT_EQ(m.can.encoders[0].zero_offset_counts, 100u);
  EXPECT_EQ(m.can.encoders[0].range, can::AngleRange::kPlusMinusPi);
  EXPECT_EQ(m.can.encoders[1].counts_per_rev, 131072u);
  EXPECT_EQ(m.can.encoders[1].zero_offset_counts, 65536u);
  EXPECT_EQ(m.can.encoders[1].range, can::AngleRange::kZeroToTwoPi);
  EXPECT_EQ(m.can.encoders[2].counts_per_rev, 65536u);  // {}: the defaults
  EXPECT_EQ(m.can.drive.pu_per_rev, 4096u);
  EXPECT_EQ(m.startup.sdo.response_timeout_ns, 50'000'000);
  EXPECT_EQ(m.startup.sdo.retries, 0);
  EXPECT_EQ(m.startup.boot_timeout_ns, 1'500'000'000);
  EXPECT_EQ(m.startup.operational_timeout_ns, 500'000);
  EXPECT_EQ(m.startup.max_boot_ups_per_node, 7);
  EXPECT_EQ(m.startup.heartbeat_producer_ms, 20);
  EXPECT_EQ(m.startup.heartbeat_timeout_factor, 4u);
  EXPECT_EQ(m.startup.heartbeat_timeout_ns(), 80'000'000);
  EXPECT_EQ(m.startup.encoder_cyclic_timer_ms, 5);
  EXPECT_EQ(m.startup.encoder_transmission_type, 1);
  EXPECT_EQ(m.startup.following_error_window_pu, 0xFFFFFFFFu);
  EXPECT_EQ(m.startup.following_error_timeout_ms, 0);
  EXPECT_EQ(m.startup.rpdo_timeout_ms, 30);
  EXPECT_EQ(m.startup.mode_display_reads, 2);
  EXPECT_EQ(m.startup.mode_display_reread_ns, 0);
  EXPECT_TRUE(m.cycle.produce_sync);  // not configurable: the process decides
  EXPECT_EQ(m.cycle.sync_counter_overflow, 0);
  EXPECT_EQ(m.cycle.pdo_missing_limit_cycles, 0u);
  EXPECT_EQ(m.drive.state_timeout_ns, 250'000'000);
  EXPECT_EQ(m.drive.quick_stop_wait_ns, 0);
  EXPECT_EQ(m.drive.disable_timeout_ns, 750'000'000);
  EXPECT_EQ(m.drive.fault_reset_attempts, 1);
  EXPECT_EQ(m.drive.max_target_step_pu, 65536u);
  EXPECT_EQ(m.shutdown.standstill_velocity_pu_s, 0);
  EXPECT_EQ(m.shutdown.standstill_timeout_ns, 100'000'000);
  EXPECT_EQ(m.shutdown.disable_timeout_ns, 200'000'000);
  EXPECT_EQ(m.node_fault_reaction, canopen::NodeFaultReaction::kReportOnly);
}

TEST(AcuConfig, OneEncoderMappingAppliesToAllThree) {
  const AcuConfig c = parse(
      "canopen:\n  encoders: {counts_per_rev: 262144, zero_offset_counts: 7, range: "
      "zero_to_two_pi}\n");
  for (const auto& e : c.canopen.can.encoders) {
    EXPECT_EQ(e.counts_per_rev, 262144u);
    EXPECT_EQ(e.zero_offset_counts, 7u);
    EXPECT_EQ(e.range, can::AngleRange::kZeroToTwoPi);
  }
}

TEST(AcuConfig, ControlSectionInRadiansAndNanoseconds) {
  const AcuConfig c = parse(R"(control:
  mode: joint
  geometry: {hinge_radius_m: 0.12, link_length_m: 0.35, platform_separation_m: 0.4}
  alignment: {heading_deg: 90, tilt_about_x_deg: -0.5, tilt_about_y_deg: 0.25}
  joints: {min_deg: 0, max_deg: 70, max_rate_deg_s: 12, max_accel_deg_s2: 30}
  slew: {max_rate_deg_s: 3, max_accel_deg_s2: 2}
  track: {max_rate_deg_s: 9, max_accel_deg_s2: 6}
  gains:
    kp: 0.2
    ki_1_s: 5
    rest_deadzone_deg: 0.03
    deadzone_fade_rate_deg_s: 0.2
    rest_filter_s: 0.1
    integrator_limit_deg: 0.5
    integrator_leak_1_s: 0.01
    velocity_feedforward_s: 0.02
    accel_feedforward_s2: 0.001
  stow: {az_deg: 180, el_deg: 45}
  workspace:
    min_elevation_deg: 15
    min_leg_transmission: 0.3
    min_middle_radius_m: 0.04
    max_condition: 10
    min_forward_rcond: 0.01
  target_lead_ms: 25
  beta_latency_ms: 0.75
  max_beta_age_ms: 40
  max_plausible_error_deg: 3
  mode_transfer_time_s: 2.5
  max_track_points: 500
)");
  const auto& k = c.control;
  EXPECT_EQ(c.loop.initial_mode, ControlMode::kJoint);
  EXPECT_DOUBLE_EQ(k.geometry.hinge_radius_m, 0.12);
  EXPECT_DOUBLE_EQ(k.geometry.link_length_m, 0.35);
  EXPECT_DOUBLE_EQ(k.geometry.platform_separation_m, 0.4);
  // Degrees to radians, checked against literal radians.
  EXPECT_NEAR(k.alignment.heading_rad, 1.5707963267948966, kTol);
  EXPECT_NEAR(k.alignment.tilt_about_x_rad, -0.008726646259971648, kTol);
  EXPECT_NEAR(k.alignment.tilt_about_y_rad, 0.004363323129985824, kTol);
  EXPECT_DOUBLE_EQ(k.joints.min_rad, 0.0);
  EXPECT_NEAR(k.joints.max_rad, 1.2217304763960306, kTol);
  EXPECT_NEAR(k.joints.max_rate_rad_s, 0.20943951023931953, kTol);
  EXPECT_NEAR(k.joints.max_accel_rad_s2, 0.5235987755982988, kTol);
  EXPECT_NEAR(k.slew.max_rate_rad_s, deg(3), kTol);
  EXPECT_NEAR(k.slew.max_accel_rad_s2, deg(2), kTol);
  EXPECT_NEAR(k.track.max_rate_rad_s, deg(9), kTol);
  EXPECT_NEAR(k.track.max_accel_rad_s2, deg(6), kTol);
  EXPECT_DOUBLE_EQ(k.gains.kp, 0.2);
  EXPECT_DOUBLE_EQ(k.gains.ki_1_s, 5.0);
  EXPECT_NEAR(k.gains.rest_deadzone_rad, 5.235987755982989e-4, kTol);
  EXPECT_NEAR(k.gains.deadzone_fade_rate_rad_s, deg(0.2), kTol);
  EXPECT_DOUBLE_EQ(k.gains.rest_filter_s, 0.1);
  EXPECT_NEAR(k.gains.integrator_limit_rad, deg(0.5), kTol);
  EXPECT_DOUBLE_EQ(k.gains.integrator_leak_1_s, 0.01);
  EXPECT_DOUBLE_EQ(k.gains.velocity_feedforward_s, 0.02);
  EXPECT_DOUBLE_EQ(k.gains.accel_feedforward_s2, 0.001);
  EXPECT_NEAR(k.stow_mount.az_rad, 3.141592653589793, kTol);
  EXPECT_NEAR(k.stow_mount.el_rad, 0.7853981633974483, kTol);
  EXPECT_NEAR(k.workspace.min_elevation_rad, deg(15), kTol);
  EXPECT_DOUBLE_EQ(k.workspace.min_leg_transmission, 0.3);
  EXPECT_DOUBLE_EQ(k.workspace.min_middle_radius_m, 0.04);
  EXPECT_DOUBLE_EQ(k.workspace.max_condition, 10.0);
  EXPECT_DOUBLE_EQ(k.workspace.min_forward_rcond, 0.01);
  // Milliseconds to nanoseconds, fractions included.
  EXPECT_EQ(k.target_lead_ns, 25'000'000);
  EXPECT_EQ(k.beta_latency_ns, 750'000);
  EXPECT_EQ(k.max_beta_age_ns, 40'000'000);
  EXPECT_NEAR(k.max_plausible_error_rad, 0.05235987755982988, kTol);
  EXPECT_DOUBLE_EQ(k.mode_transfer_time_s, 2.5);
  EXPECT_EQ(k.max_track_points, 500u);
}

TEST(AcuConfig, SupervisionSectionInRadians) {
  const AcuConfig c = parse(R"(supervision:
  encoder_missing_hold_cycles: 2
  encoder_missing_quick_stop_cycles: 0
  beta_alpha_threshold_deg: 1
  beta_alpha_debounce_cycles: 4
  following_error_threshold_deg: 0.5
  following_error_debounce_cycles: 5
  command_limited_cycles: 0
)");
  const auto& s = c.supervision;
  EXPECT_EQ(s.encoder_missing_hold_cycles, 2);
  EXPECT_EQ(s.encoder_missing_quick_stop_cycles, 0);
  EXPECT_NEAR(s.beta_alpha_threshold_rad, 0.017453292519943295, kTol);
  EXPECT_EQ(s.beta_alpha_debounce_cycles, 4);
  EXPECT_NEAR(s.following_error_threshold_rad, 0.008726646259971648, kTol);
  EXPECT_EQ(s.following_error_debounce_cycles, 5);
  EXPECT_EQ(s.command_limited_cycles, 0);
}

TEST(AcuConfig, TrackingSectionInRadiansAndNanoseconds) {
  const AcuConfig c = parse(R"(canopen:
  nodes: {receiver: 0x22}
  receiver: {expected: true, lost_timeout_ms: 300}
tracking:
  mode: conical
  beamwidth_deg: 0.5
  scan_period_s: 1.5
  receiver_latency_ms: 35
  sidelobe_guard_db: 12
)");
  const auto& t = c.tracking;
  EXPECT_EQ(t.mode, tracking::TrackingMode::kConicalScan);
  EXPECT_NEAR(t.beamwidth_rad, 0.008726646259971648, kTol);
  EXPECT_EQ(t.scan_period_s, 1.5);
  EXPECT_EQ(t.receiver_latency_ns, 35'000'000);
  EXPECT_EQ(t.sidelobe_guard_db, 12.0);
  EXPECT_EQ(t.step_fraction, tracking::TrackingConfig{}.step_fraction);
  EXPECT_EQ(c.canopen.can.nodes.receiver_node, 0x22);
  EXPECT_TRUE(c.canopen.receiver.expected);
  EXPECT_EQ(c.canopen.receiver.lost_timeout_ns, 300'000'000);
  // Absent: program track alone, and no receiver expected.
  EXPECT_EQ(parse("").tracking.mode, tracking::TrackingMode::kProgram);
  EXPECT_FALSE(parse("").canopen.receiver.expected);
}

TEST(AcuConfig, LoopSectionSetsTheControlCycleToo) {
  const AcuConfig c = parse(R"(loop:
  cycle_ms: 20
  input_window_ms: 2.5
  rt_priority: 80
  cpus: [1, 0]
  lock_memory: false
  enable_on_start: false
  shutdown_timeout_s: 1.5
  telemetry_ring_samples: 128
)");
  EXPECT_EQ(c.loop.cycle_ns, 20'000'000);
  EXPECT_EQ(c.control.cycle_ns, 20'000'000);
  EXPECT_EQ(c.loop.input_window_ns, 2'500'000);
  EXPECT_EQ(c.loop.rt_priority, 80);
  EXPECT_EQ(c.loop.cpus, (std::vector<int>{1, 0}));
  EXPECT_FALSE(c.loop.lock_memory);
  EXPECT_FALSE(c.loop.enable_on_start);
  EXPECT_EQ(c.loop.shutdown_timeout_ns, 1'500'000'000);
  EXPECT_EQ(c.loop.telemetry_ring_samples, 128u);
}

// ---- errors from the file: file, line and field ----

TEST(AcuConfigErrors, UnknownKeys) {
  EXPECT_THAT(error_of("canopen: {}\nplant: {}\n"),
              StartsWith("acu.yaml:2: plant: unknown key (expected one of: canopen, control, "
                         "tracking, supervision, loop, calibration)"));
  EXPECT_THAT(error_of("tracking: {mode: monopulse}\n"),
              StartsWith("acu.yaml:1: tracking.mode: expected one of"));
  EXPECT_THAT(error_of("tracking: {mode: conical}\n"),
              HasSubstr("tracking.mode: conical needs the tracking receiver"));
  EXPECT_THAT(error_of("tracking: {beamwidth_deg: 0}\n"),
              StartsWith("acu.yaml:1: tracking.beamwidth_deg: expected a number"));
  EXPECT_THAT(error_of("control:\n  joints:\n    min_deg: 5\n    max_degs: 60\n"),
              StartsWith("acu.yaml:4: control.joints.max_degs: unknown key"));
  // produce_sync is the process's decision, not the file's.
  EXPECT_THAT(error_of("canopen:\n  cycle: {produce_sync: false}\n"),
              StartsWith("acu.yaml:2: canopen.cycle.produce_sync: unknown key"));
}

TEST(AcuConfigErrors, WrongTypes) {
  EXPECT_EQ(error_of("control:\n  joints: {max_deg: \"60\"}\n"),
            "acu.yaml:2: control.joints.max_deg: expected a number, got \"60\" (a quoted string)");
  EXPECT_EQ(error_of("loop:\n  lock_memory: yes\n"),
            "acu.yaml:2: loop.lock_memory: expected true or false, got \"yes\"");
  EXPECT_EQ(error_of("\nsupervision: [1, 2]\n"),
            "acu.yaml:2: supervision: expected a mapping, got a list of 2 items");
  EXPECT_EQ(error_of("control:\n  mode: patent\n"),
            "acu.yaml:2: control.mode: expected one of joint, workspace, got \"patent\"");
  EXPECT_EQ(error_of("- 1\n"), "acu.yaml:1: <root>: expected a mapping, got a list of 1 item");
}

TEST(AcuConfigErrors, OutOfRange) {
  EXPECT_EQ(error_of("loop:\n  rt_priority: 100\n"),
            "acu.yaml:2: loop.rt_priority: expected an integer in [0, 99], got \"100\"");
  EXPECT_EQ(error_of("control:\n  slew:\n    max_rate_deg_s: 0\n"),
            "acu.yaml:3: control.slew.max_rate_deg_s: expected a number in (0, 360], got \"0\"");
  EXPECT_EQ(error_of("canopen:\n  startup:\n    sdo: {response_timeout_ms: -1}\n"),
            "acu.yaml:3: canopen.startup.sdo.response_timeout_ms: expected a number in (0, "
            "3600000], got \"-1\"");
  EXPECT_EQ(error_of("canopen:\n  nodes: {drives: [1, 2, 128]}\n"),
            "acu.yaml:2: canopen.nodes.drives[2]: expected an integer in [1, 127], got \"128\"");
  EXPECT_THAT(error_of("canopen:\n  startup: {encoder_transmission_type: 252}\n"),
              StartsWith("acu.yaml:2: canopen.startup.encoder_transmission_type: expected "
                         "1..240 (every n SYNCs) or 254/255"));
  EXPECT_EQ(error_of("canopen:\n  cycle: {sync_counter_overflow: 1}\n"),
            "acu.yaml:2: canopen.cycle.sync_counter_overflow: expected 0 or 2..240, got \"1\"");
  EXPECT_EQ(error_of("loop:\n  input_window_ms: 0.0000001\n"),
            "acu.yaml:2: loop.input_window_ms: expected a number in (0, 1000] in whole "
            "nanoseconds, got \"0.0000001\"");
  EXPECT_EQ(error_of("control:\n  stow: {az_deg: 360}\n"),
            "acu.yaml:2: control.stow.az_deg: expected a number in [0, 360), got \"360\"");
}

TEST(AcuConfigErrors, WrongListLengths) {
  EXPECT_EQ(error_of("canopen:\n  nodes:\n    encoders: [0x11, 0x12]\n"),
            "acu.yaml:3: canopen.nodes.encoders: expected a list of 3 node ids (legs 1..3), got "
            "a list of 2 items");
  EXPECT_EQ(error_of("canopen:\n  encoders:\n    - {}\n    - {}\n"),
            "acu.yaml:3: canopen.encoders: expected a list of 3 encoder mappings (legs 1..3), got "
            "a list of 2 items");
}

TEST(AcuConfigErrors, ChecksAcrossFields) {
  EXPECT_EQ(error_of("loop:\n  cpus: [0, 1, 0]\n"),
            "acu.yaml:2: loop.cpus[2]: CPU 0 is listed twice (also loop.cpus[0])");
  EXPECT_EQ(error_of("loop:\n  cycle_ms: 10\n  input_window_ms: 10\n"),
            "acu.yaml:3: loop.input_window_ms: input_window_ms (10 ms) must be shorter than "
            "cycle_ms (10 ms)");
  // Only the cycle given: reported there (the window is the default 3 ms).
  EXPECT_EQ(error_of("\nloop:\n  cycle_ms: 2\n"),
            "acu.yaml:3: loop.cycle_ms: input_window_ms (3 ms) must be shorter than cycle_ms "
            "(2 ms)");
  EXPECT_EQ(error_of("canopen:\n  nodes:\n    drives: [1, 2, 0x11]\n"),
            "acu.yaml:3: canopen.nodes.drives[2]: node id 17 (0x11) is also "
            "canopen.nodes.encoders[0] (default)");
  EXPECT_EQ(error_of("canopen:\n  nodes:\n    drives: [1, 2, 3]\n    encoders: [4, 5, 2]\n"),
            "acu.yaml:4: canopen.nodes.encoders[2]: node id 2 (0x02) is also "
            "canopen.nodes.drives[1]");
  EXPECT_EQ(error_of("canopen:\n  encoders: {counts_per_rev: 4096, zero_offset_counts: 4096}\n"),
            "acu.yaml:2: canopen.encoders.zero_offset_counts: zero_offset_counts (4096) must be "
            "below counts_per_rev (4096)");
  EXPECT_EQ(error_of("control:\n  joints:\n    min_deg: 40\n    max_deg: 30\n"),
            "acu.yaml:4: control.joints.max_deg: min_deg (40) must be below max_deg (30)");
}

TEST(AcuConfigErrors, ValidateFindingsNameTheSourceAndSection) {
  // ki·T = 60/s × 10 ms = 0.6: unstable, known only with the cycle.
  EXPECT_THAT(error_of("control:\n  gains: {ki_1_s: 60}\n"),
              StartsWith("acu.yaml: control: gains.ki_1_s: 60 /s is unstable"));
  EXPECT_THAT(error_of("control:\n  geometry: {link_length_m: 0.1}\n"),
              StartsWith("acu.yaml: control: geometry.platform_separation_m:"));
}

TEST(AcuConfigErrors, SyntaxAndMissingFile) {
  EXPECT_THAT(error_of("loop:\n  cpus: [0, 1\n"), StartsWith("acu.yaml:"));
  EXPECT_THAT(error_of("loop:\n  cpus: [0, 1\n"), HasSubstr("YAML syntax error"));
  EXPECT_THAT(error_of("loop: {}\nloop: {}\n"),
              StartsWith("acu.yaml:2: loop: duplicate key (first given on line 1)"));
  try {
    load_acu_config("/nonexistent/acu.yaml");
    ADD_FAILURE() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/acu.yaml: cannot open the file");
  }
}

// ---- validate() on structs built in code ----

TEST(AcuConfigValidate, PrefixesEachSection) {
  AcuConfig c = default_acu_config();
  c.canopen.startup.sdo.retries = 11;
  EXPECT_EQ(validate(c), "canopen: startup.sdo.retries: must be 0..10");
  c = default_acu_config();
  c.control.joints.max_rate_rad_s = 0.0;
  EXPECT_EQ(validate(c), "control: joints.max_rate_deg_s: expected a number in (0, 360], got 0");
  c = default_acu_config();
  c.supervision.encoder_missing_hold_cycles = 0;
  EXPECT_EQ(validate(c),
            "supervision: encoder_missing_hold_cycles: expected a number in [1, 1000000], got 0");
}

TEST(AcuConfigValidate, TrackingChecks) {
  AcuConfig c = default_acu_config();
  c.tracking.dwell_time_s = 0.0;
  EXPECT_EQ(validate(c), "tracking.dwell_time_s: expected a number in (0, 600], got 0");
}

TEST(AcuConfigValidate, LoopChecks) {
  const auto with = [](auto change) {
    AcuConfig c = default_acu_config();
    change(c.loop);
    return validate(c);
  };
  EXPECT_EQ(with([](LoopConfig& l) { l.cycle_ns = 0; }), "loop.cycle_ns: expected > 0, got 0");
  EXPECT_EQ(with([](LoopConfig& l) { l.cycle_ns = 20'000'000; }),
            "loop.cycle_ns: 20000000 differs from control.cycle_ns (10000000)");
  EXPECT_THAT(with([](LoopConfig& l) { l.input_window_ns = 10'000'000; }),
              StartsWith("loop.input_window_ns: "));
  EXPECT_THAT(with([](LoopConfig& l) { l.input_window_ns = 0; }),
              StartsWith("loop.input_window_ns: "));
  EXPECT_EQ(with([](LoopConfig& l) { l.rt_priority = -1; }),
            "loop.rt_priority: expected 0..99, got -1");
  EXPECT_EQ(with([](LoopConfig& l) {
              l.cpus = {0, 1024};
            }),
            "loop.cpus[1]: expected 0..1023, got 1024");
  EXPECT_EQ(with([](LoopConfig& l) { l.cpus = {3, 1, 3}; }), "loop.cpus[2]: CPU 3 is also cpus[0]");
  EXPECT_EQ(with([](LoopConfig& l) { l.shutdown_timeout_ns = 0; }),
            "loop.shutdown_timeout_ns: expected > 0, got 0");
  EXPECT_EQ(with([](LoopConfig& l) { l.telemetry_ring_samples = 0; }),
            "loop.telemetry_ring_samples: expected > 0, got 0");
  EXPECT_EQ(with([](LoopConfig& l) { l.cpus = {0, 1}; }), "");
}

}  // namespace
}  // namespace zenith::ctl
