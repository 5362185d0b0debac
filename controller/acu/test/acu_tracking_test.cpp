// The ACU core with a tracking receiver, against the real plant running one (in_process_plant.hpp):
// the receiver brought up beside the network, its levels reaching the tracker, and a conical scan
// that moves the pointing onto a beacon the program track misses, and its telemetry on the sky.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "controller/acu/acu_core.hpp"
#include "controller/acu/telemetry_fill.hpp"
#include "controller/acu/test/in_process_plant.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl {
namespace {

using testing::InProcessPlant;
using testing::kSec;

constexpr int kCyclesPerSecond = 100;

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return rad_to_deg(std::atan2(a.cross(b).norm(), a.dot(b)));
}

plant::PlantSetup ideal_plant() {
  plant::PlantSetup s = plant::default_plant_setup();
  s.params = plant::profile("ideal");
  return s;
}

AcuConfig tracking_acu(tracking::TrackingMode mode) {
  AcuConfig c = default_acu_config();
  c.canopen.receiver.expected = true;
  c.tracking.mode = mode;
  return c;
}

/// Where the mount holds after its boot, on the sky (site frame).
plant::SitePointing hold_on_the_sky() {
  AcuCore core(default_acu_config());
  InProcessPlant plant(ideal_plant(), core);
  plant.power_on();
  plant.start_core();
  plant.run_cycles_until([&] { return core.phase() == AcuPhase::kHolding; }, kCyclesPerSecond);
  plant.cycles(kCyclesPerSecond);
  return plant.model().site().pointing(plant.true_boresight());
}

struct TrackingRun {
  double before_deg = 0.0;  ///< boresight to beacon once holding
  double after_deg = 0.0;   ///< ... after 60 s
  double correction_deg = 0.0;
  std::uint32_t estimates = 0;
  std::uint64_t samples = 0;
  bool alive = false, locked = false;
  std::uint64_t bad_frames = 0, unknown_ids = 0;
  std::uint32_t faults = 0;
  AcuTelemetrySample telemetry{};  ///< the telemetry of the last cycle
  long allocations = -1;           ///< in the core and the telemetry over the last 5 s, tracking
};

AcuTelemetrySample telemetry_of(const AcuCore& core) {
  AcuTelemetrySample t{};
  fill_telemetry(core, CycleFigures{}, LoopCounters{}, t);
  return t;
}

/// Holding for 60 s in `mode` with a beacon 0.3° above the hold, where program track never looks.
TrackingRun hold_beside_a_beacon(tracking::TrackingMode mode) {
  const plant::SitePointing hold = hold_on_the_sky();
  plant::PlantSetup setup = ideal_plant();
  plant::rf::RfConfig rf;
  rf.beacon.kind = plant::rf::BeaconKind::track;
  const double el_deg = hold.elevation_deg + 0.3;
  rf.beacon.track = {{0.0, hold.azimuth_deg, el_deg}, {10000.0, hold.azimuth_deg, el_deg}};
  setup.rf = rf;
  const double az = deg_to_rad(hold.azimuth_deg), el = deg_to_rad(el_deg);
  const Eigen::Vector3d beacon(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el),
                               std::sin(el));  // ENU, azimuth clockwise from north

  AcuCore core(tracking_acu(mode));
  InProcessPlant plant(setup, core);
  plant.power_on();
  plant.start_core();
  TrackingRun r;
  if (!plant.run_cycles_until([&] { return core.phase() == AcuPhase::kHolding; },
                              kCyclesPerSecond)) {
    return r;
  }
  const auto off_beacon_deg = [&] {
    return angle_deg(plant.model().site().pointing(plant.true_boresight()).direction_site, beacon);
  };
  r.before_deg = off_beacon_deg();
  plant.cycles(55 * kCyclesPerSecond);
  // The last 5 s as the loop runs them: a cycle, then its telemetry.
  AcuTelemetrySample t{};
  plant.core_allocations = 0;
  long telemetry_allocations = 0;
  for (int i = 0; i < 5 * kCyclesPerSecond; ++i) {
    plant.cycle();
    const long before = zenith::testing::allocation_count();
    fill_telemetry(core, CycleFigures{}, LoopCounters{}, t);
    telemetry_allocations += zenith::testing::allocation_count() - before;
  }
  r.allocations = plant.core_allocations + telemetry_allocations;
  r.after_deg = off_beacon_deg();
  const canopen::ReceiverLink& rx = core.master().receiver();
  r.alive = rx.alive();
  r.locked = rx.sample().locked;
  r.samples = rx.sample().count;
  r.bad_frames = rx.counters().bad_frames;
  r.unknown_ids = core.master().counters().rx_unknown_id;
  r.correction_deg = rad_to_deg(core.tracker_outputs().correction_rad.norm());
  r.estimates = core.tracker_outputs().estimates;
  r.faults = core.faults();
  r.telemetry = t;
  return r;
}

TEST(AcuTracking, ConicalScanOnTheReceiverMovesThePointingOntoTheBeacon) {
  const TrackingRun conical = hold_beside_a_beacon(tracking::TrackingMode::kConicalScan);
  EXPECT_NEAR(conical.before_deg, 0.3, 0.02);
  EXPECT_TRUE(conical.alive);
  EXPECT_TRUE(conical.locked);
  EXPECT_GT(conical.samples, 50u * 60u) << "a TPDO on every SYNC";
  EXPECT_EQ(conical.bad_frames, 0u);
  EXPECT_EQ(conical.unknown_ids, 0u) << "the receiver's frames are the link's";
  EXPECT_GT(conical.estimates, 10u);
  EXPECT_GT(conical.correction_deg, 0.15) << "a correction towards the beacon";
  EXPECT_EQ(conical.faults, 0u);
  EXPECT_EQ(conical.allocations, 0) << "the tracker and its telemetry, cycle after cycle";
  // The scan circles the beacon: the boresight stays about the scan radius from it.
  const double radius_deg = rad_to_deg(tracking::scan_radius_rad(tracking::TrackingConfig{}));
  EXPECT_LT(conical.after_deg, radius_deg + 0.05);

  // The telemetry on the sky: the beacon is straight above the hold, so the correction is along
  // the elevation, and it is the tracker's, rotated.
  const AcuTelemetrySample& t = conical.telemetry;
  EXPECT_EQ(t.tracking_mode, zenith_acu_kTrackingConical);
  EXPECT_EQ(t.tracking_state, zenith_acu_kTrackingStateTracking);
  EXPECT_EQ(t.tracking_estimates, conical.estimates);
  EXPECT_TRUE(t.receiver_locked);
  EXPECT_GT(t.receiver_received_ns, 0);
  EXPECT_GT(t.receiver_cn0_dbhz, 30.0);
  EXPECT_LT(t.receiver_level_dbm, 0.0);
  EXPECT_GT(t.tracking_correction_el_deg, 0.15);
  EXPECT_LT(std::abs(t.tracking_correction_xel_deg), 0.1 * t.tracking_correction_el_deg);
  EXPECT_NEAR(std::hypot(t.tracking_correction_xel_deg, t.tracking_correction_el_deg),
              conical.correction_deg, 1e-9);
  // One period's estimate (noisy) of the beacon from the scan centre: well inside the 0.3°.
  EXPECT_LT(std::hypot(t.tracking_offset_xel_deg, t.tracking_offset_el_deg), 0.1);

  // Program track with the same receiver: levels come, nothing moves.
  const TrackingRun program = hold_beside_a_beacon(tracking::TrackingMode::kProgram);
  EXPECT_GT(program.samples, 50u * 60u);
  EXPECT_EQ(program.correction_deg, 0.0);
  EXPECT_EQ(program.telemetry.tracking_mode, zenith_acu_kTrackingProgram);
  EXPECT_EQ(program.telemetry.tracking_state, zenith_acu_kTrackingStateProgram);
  EXPECT_TRUE(program.telemetry.receiver_locked);
  EXPECT_EQ(program.telemetry.tracking_correction_el_deg, 0.0);
  EXPECT_NEAR(program.after_deg, 0.3, 0.02);
}

TEST(AcuTracking, WithoutAReceiverNothingTracksAndTheBusIsAsBefore) {
  AcuCore core(default_acu_config());
  InProcessPlant plant(ideal_plant(), core);
  plant.power_on();
  plant.start_core();
  plant.cycles(2 * kCyclesPerSecond);
  EXPECT_FALSE(core.tracking_enabled());
  EXPECT_EQ(core.master().receiver().sample().count, 0u);
  EXPECT_EQ(core.inputs().reference_offset_rad, Vec2::Zero());
  const AcuTelemetrySample t = telemetry_of(core);
  EXPECT_EQ(t.tracking_mode, zenith_acu_kTrackingProgram);
  EXPECT_EQ(t.tracking_state, zenith_acu_kTrackingStateProgram);
  EXPECT_EQ(t.tracking_estimates, 0u);
  EXPECT_FALSE(t.receiver_locked);
  EXPECT_EQ(t.receiver_received_ns, 0);
  for (const double v :
       {t.receiver_level_dbm, t.receiver_cn0_dbhz, t.tracking_offset_xel_deg,
        t.tracking_offset_el_deg, t.tracking_correction_xel_deg, t.tracking_correction_el_deg}) {
    EXPECT_EQ(v, 0.0);
  }
}

TEST(AcuTracking, TrackingModeCommandNeedsTheReceiver) {
  for (bool expected : {false, true}) {
    AcuConfig config = default_acu_config();
    config.canopen.receiver.expected = expected;
    AcuCore core(config);
    InProcessPlant plant(ideal_plant(), core);
    plant.power_on();
    plant.start_core();
    ASSERT_TRUE(plant.run_cycles_until([&] { return core.phase() == AcuPhase::kHolding; },
                                       kCyclesPerSecond));
    LoopCommand c;
    c.action = LoopAction::kTrackingMode;
    c.tracking_mode = tracking::TrackingMode::kStepTrack;
    const std::optional<CommandResult> r = plant.cycle(&c);
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->outcome, expected ? CommandOutcome::kApplied : CommandOutcome::kRefused);
    plant.cycles(2);
    EXPECT_EQ(core.tracker().mode(),
              expected ? tracking::TrackingMode::kStepTrack : tracking::TrackingMode::kProgram);
    if (expected) {
      EXPECT_EQ(core.tracker_outputs().mode, tracking::TrackingMode::kStepTrack);
    }
  }
}

}  // namespace
}  // namespace zenith::ctl
