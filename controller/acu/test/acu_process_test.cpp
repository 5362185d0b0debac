// zenith-acu as a process against zenith-plant on the built-in bus in virtual time: boot and
// enable, steps and an overhead pass in both modes, an encoder dropout, SIGTERM, a restart.
#include <gtest/gtest.h>

#include <cmath>

#include "acu_bench.hpp"
#include "controller/control/overhead_pass.hpp"
#include "controller/control/site_frame.hpp"

using namespace zenith;
using namespace zenith::acu_test;

namespace {

constexpr std::uint8_t kOperationEnabled = 5;  // canopen::DriveState::kOperationEnabled

Eigen::Vector3d vec(const double (&v)[3]) { return {v[0], v[1], v[2]}; }

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return ctl::rad_to_deg(std::atan2(a.cross(b).norm(), a.dot(b)));
}

const plant::TruthSample* truth_at(const std::vector<plant::TruthSample>& truth, std::int64_t t) {
  for (const auto& s : truth) {
    if (s.t_ns == t) return &s;
  }
  return nullptr;
}

struct ErrorStats {
  double rms_deg = 0, max_deg = 0;
  std::int64_t max_t_ns = 0;
  int samples = 0;
};

/// True boresight against the commanded one at each telemetry cycle in [from, to).
ErrorStats pointing_error(AcuBench& bench, std::int64_t from, std::int64_t to) {
  const auto& telemetry = bench.telemetry();
  const auto& truth = bench.truth();
  ErrorStats e;
  double sum = 0;
  for (const auto& t : telemetry) {
    if (t.t_ns < from || t.t_ns >= to) continue;
    const auto* s = truth_at(truth, t.t_ns);
    if (s == nullptr) continue;
    const double err = angle_deg(vec(s->boresight_base), vec(t.commanded_boresight));
    sum += err * err;
    if (err > e.max_deg) {
      e.max_deg = err;
      e.max_t_ns = t.t_ns;
    }
    if (std::getenv("ZENITH_ACU_TRACE")) {
      std::printf("trace t %.2f err %.5f est_err %.5f flags %u el %.3f\n",
                  static_cast<double>(t.t_ns) * 1e-9, err,
                  angle_deg(vec(s->boresight_base), vec(t.beta_estimate)), t.control_flags,
                  t.commanded_el_deg);
    }
    ++e.samples;
  }
  if (e.samples > 0) e.rms_deg = std::sqrt(sum / e.samples);
  return e;
}

std::string plant_yaml_ideal_geometry() {
  // Typical drives, gears, encoders and wind; the mechanism as designed (an ideal mount: no
  // build, assembly or site errors): the case the tuning target of 0.01° RMS is about.
  return "profile: typical\n"
         "ideal_mount: true\n";
}

}  // namespace

TEST(AcuProcess, BootsEnablesAndHoldsWithSyncEveryTenMilliseconds) {
  AcuBench bench;
  bench.run_until(1500 * kMs);
  const auto& last = bench.latest();
  EXPECT_EQ(last.state, zenith_acu_kStateHolding);
  for (int leg = 0; leg < 3; ++leg) {
    EXPECT_EQ(last.drive_state[leg], kOperationEnabled) << "leg " << leg;
    EXPECT_TRUE(last.target_sent[leg]);
  }
  EXPECT_EQ(last.faults, 0u);
  // The state went init → standby → holding, each once, in the telemetry of every cycle...
  std::vector<int> states;
  std::uint64_t seq = 0;
  for (const auto& t : bench.telemetry()) {
    EXPECT_EQ(t.seq, seq++) << "telemetry gap";
    if (states.empty() || states.back() != t.state) states.push_back(t.state);
  }
  EXPECT_EQ(states, (std::vector<int>{zenith_acu_kStateInit, zenith_acu_kStateStandby,
                                      zenith_acu_kStateHolding}));
  // ...and the status topic keeps the latest for late joiners.
  const auto statuses = bench.statuses();
  ASSERT_FALSE(statuses.empty());
  EXPECT_EQ(statuses.back().state, zenith_acu_kStateHolding);
  EXPECT_EQ(statuses.back().seq, 2u);
  // SYNC from the ACU on its absolute deadlines: one per 10 ms, late only by the frames
  // queued ahead of it on the wire (start-up SDO traffic; later at most one frame).
  std::vector<std::int64_t> syncs;
  for (const auto& f : bench.frames()) {
    if (f.frame.id == 0x080) syncs.push_back(f.t_ns);
  }
  ASSERT_GT(syncs.size(), 140u);
  for (std::size_t i = 1; i < syncs.size(); ++i) {
    const double period = static_cast<double>(syncs[i] - syncs[i - 1]);
    EXPECT_NEAR(period, 10e6, syncs[i] > 500 * kMs ? 0.2e6 : 1.5e6) << "SYNC " << i;
  }
  // Drive targets follow each SYNC within the input window and before the next SYNC.
  int rpdos = 0;
  for (const auto& f : bench.frames()) rpdos += (f.frame.id == 0x201) ? 1 : 0;
  EXPECT_GT(rpdos, 100);
  // Holding keeps the mount still.
  const auto& truth = bench.truth();
  ASSERT_GT(truth.size(), 100u);
  const auto* a = truth_at(truth, 1000 * kMs);
  const auto* b = truth_at(truth, 1490 * kMs);
  ASSERT_TRUE(a && b);
  EXPECT_LT(angle_deg(vec(a->boresight_base), vec(b->boresight_base)), 0.005);
}

class AcuProcessModes : public ::testing::TestWithParam<const char*> {
 protected:
  bool workspace() const { return std::string(GetParam()) == "workspace"; }
  BenchOptions options() const {
    BenchOptions o;
    o.plant_yaml = plant_yaml_ideal_geometry();
    o.acu_args = {"--mode", GetParam()};
    if (const char* yaml = std::getenv("ZENITH_ACU_TEST_YAML")) o.acu_yaml = yaml;
    return o;
  }
};

TEST_P(AcuProcessModes, StepSettlesOnTheTarget) {
  AcuBench bench(options());
  bench.run_until(1005 * kMs);
  ASSERT_EQ(bench.latest().state, zenith_acu_kStateHolding);
  EXPECT_EQ(bench.latest().mode, workspace() ? 1 : 0);
  const double az_deg = 60.0, el_deg = 70.0;
  const auto ack = bench.command(zenith_acu_kCommandPointTo, 1100 * kMs, az_deg, el_deg);
  ASSERT_EQ(ack.result, zenith_acu_kAckAccepted) << ack.reason;
  bench.run_until(1200 * kMs);
  const auto applied = bench.wait_ack(ack.command_seq, true);
  EXPECT_EQ(applied.result, zenith_acu_kAckApplied) << applied.reason;
  EXPECT_EQ(applied.t_ns, 1100 * kMs);  // the first SYNC at or after at_ns (on a deadline)
  EXPECT_EQ(bench.latest().state, zenith_acu_kStateTracking);

  bench.run_until(12 * kS);
  const auto& last = bench.latest();
  EXPECT_EQ(last.state, zenith_acu_kStateHolding);
  EXPECT_NEAR(last.commanded_az_deg, az_deg, 1e-6);
  EXPECT_NEAR(last.commanded_el_deg, el_deg, 1e-6);
  // The estimate as a site direction: where the encoders say the antenna is, on the target.
  ASSERT_TRUE(last.beta_estimate_valid);
  EXPECT_NEAR(last.estimated_el_deg, el_deg, workspace() ? 0.03 : 0.3);
  EXPECT_NEAR(last.estimated_az_deg, az_deg, workspace() ? 0.1 : 1.0);  // el 70: ×2.9 on the sky
  // Settled: the last two seconds against the command.
  const ErrorStats settled = pointing_error(bench, 10 * kS, 12 * kS);
  ASSERT_GT(settled.samples, 150);
  // At rest the β estimate sits on a lattice up to 0.015° from the truth (16-bit encoders),
  // which the integrator's dead zone respects (docs/control-tuning.md); joint mode keeps the
  // drive side's static errors (gravity through the gear compliance, backlash, homing).
  if (workspace()) {
    EXPECT_LT(settled.max_deg, 0.02);
    EXPECT_LT(settled.rms_deg, 0.015);
  } else {
    EXPECT_LT(settled.max_deg, 0.2);
  }
  RecordProperty("settled_max_deg", std::to_string(settled.max_deg));
  std::printf("%s step: settled error max %.5f deg rms %.5f deg\n", GetParam(), settled.max_deg,
              settled.rms_deg);
}

TEST_P(AcuProcessModes, OverheadPassThroughZenith) {
  AcuBench bench(options());
  bench.run_until(1005 * kMs);
  ASSERT_EQ(bench.latest().state, zenith_acu_kStateHolding);
  ctl::OverheadPass pass;
  pass.max_elevation_rad = ctl::deg_to_rad(89.9);
  pass.culmination_ns = 40 * kS;
  const ctl::ProgramTrackCommand table = ctl::pass_table(pass, 10 * kS, 70 * kS, 1 * kS);
  std::vector<zenith_acu_TrackPoint> points;
  for (const auto& p : table.points) {
    points.push_back({p.t_ns, ctl::rad_to_deg(p.site.az_rad), ctl::rad_to_deg(p.site.el_rad)});
  }
  const auto ack =
      bench.command(zenith_acu_kCommandProgramTrack, 1100 * kMs, 0, 0, 1, std::move(points));
  ASSERT_EQ(ack.result, zenith_acu_kAckAccepted) << ack.reason;
  bench.run_until(70 * kS);
  // Culmination ± 20 s: through zenith at the pass's peak rate.
  const ErrorStats e = pointing_error(bench, 20 * kS, 60 * kS);
  ASSERT_GT(e.samples, 3900);
  EXPECT_EQ(bench.latest().faults, 0u);
  // With the typical 5 m/s wind the workspace figure was 0.0124° with the upper encoders'
  // eccentricities in phase (common to all three, so that they largely cancelled): the wind
  // balances gravity on one leg and throws the joint across its backlash (docs/acu.md,
  // docs/control-tuning.md). With each encoder's eccentricity and second harmonic at its own
  // drawn phase it is 0.0158°. Without wind (the tuning target): WorkspacePassWithoutWind...
  // This bound (PNT-2's figure) catches regressions.
  if (workspace()) {
    EXPECT_LT(e.rms_deg, 0.02);
  } else {
    EXPECT_LT(e.rms_deg, 0.1);
  }
  RecordProperty("pass_rms_deg", std::to_string(e.rms_deg));
  std::printf("%s pass: error rms %.5f deg max %.5f deg at %.2f s (peak rate %.2f deg/s)\n",
              GetParam(), e.rms_deg, e.max_deg, static_cast<double>(e.max_t_ns) * 1e-9,
              ctl::rad_to_deg(ctl::pass_peak_rate_rad_s(pass)));
}

INSTANTIATE_TEST_SUITE_P(Modes, AcuProcessModes, ::testing::Values("joint", "workspace"),
                         [](const auto& test_info) { return std::string(test_info.param); });

TEST(AcuProcess, EncoderDropoutReachesTheSafeStateWithinThreeCycles) {
  AcuBench bench;
  bench.run_until(1005 * kMs);
  ASSERT_EQ(bench.latest().state, zenith_acu_kStateHolding);
  const std::int64_t fault_at = 1505 * kMs;
  bench.plant_fault("encoder_2", "dropout", fault_at, 0);
  bench.run_until(2 * kS);
  // The encoder's last frame before the dropout, from the bus log.
  std::int64_t last_frame = 0;
  for (const auto& f : bench.frames()) {
    if (f.frame.id == 0x192 && f.t_ns < fault_at) last_frame = f.t_ns;  // TPDO1 of node 0x12
  }
  ASSERT_GT(last_frame, 1400 * kMs);
  std::int64_t fault_seen = 0;
  for (const auto& t : bench.telemetry()) {
    if (t.t_ns > fault_at && t.state == zenith_acu_kStateFault) {
      fault_seen = t.t_ns;
      EXPECT_EQ(t.reaction, 1) << "hold";
      EXPECT_NE(t.faults & 1u, 0u) << "encoder frames missing";
      break;
    }
  }
  ASSERT_GT(fault_seen, 0) << "no fault after the dropout";
  // Safe state (hold, frozen targets) within 3 cycles of the first frame that did not come.
  const std::int64_t first_missing = last_frame + 10 * kMs;
  EXPECT_LE(fault_seen - first_missing, 3 * 10 * kMs)
      << "first missing frame due " << first_missing << ", fault at " << fault_seen;
  // Frozen targets from then on.
  const auto& last = bench.latest();
  for (const auto& t : bench.telemetry()) {
    if (t.t_ns <= fault_seen + 10 * kMs) continue;
    for (int leg = 0; leg < 3; ++leg) EXPECT_EQ(t.target_rad[leg], last.target_rad[leg]);
  }
}

TEST(AcuProcess, SigtermDisablesTheDrivesBeforeExiting) {
  AcuBench bench;
  bench.run_until(1005 * kMs);
  ASSERT_EQ(bench.latest().state, zenith_acu_kStateHolding);
  EXPECT_EQ(bench.stop_acu(SIGTERM), 0);
  // Without SYNC the plant publishes its truth every 100 ms: after 250 ms the newest sample is
  // from after the exit, however far virtual time ran while the ACU was exiting.
  bench.run_for(250 * kMs);
  const auto& truth = bench.truth();
  ASSERT_FALSE(truth.empty());
  for (int leg = 0; leg < 3; ++leg) {
    // PowerState::kSwitchOnDisabled in the plant (plant/canopen/cia402 state order).
    EXPECT_EQ(truth.back().drives[leg].statusword & 0x4F, 0x40) << "leg " << leg;
    EXPECT_EQ(truth.back().drives[leg].nmt_state, 127) << "pre-operational";
  }
  EXPECT_EQ(bench.statuses().back().state, zenith_acu_kStateStopped);
}

// An ACU whose bench dies while it waits for its readers gets SIGTERM: it must end then, before
// touching the drives, not wait out the 20 s first (it outlived its parent by that much).
TEST(AcuProcess, AStopWhileWaitingForReadersEndsTheWaitAtOnce) {
  const dds::DomainLease lease;
  dds::Participant participant(lease.id());
  can::sim::DaemonProcess daemon(ZENITH_CANBUS_PATH, true);
  ChildProcess acu(ZENITH_ACU_PATH,
                   {"--bus", daemon.uri(), "--dds-domain", std::to_string(lease.id()),
                    "--wait-for-readers", "1", "--no-lock-memory"},
                   "");
  ASSERT_TRUE(dds::wait_for_writer_on(participant, dds::contract::kAcuTelemetry.name,
                                      std::chrono::seconds(15)))
      << "the ACU's telemetry writer never appeared (no reader matches it)";
  acu.signal(SIGTERM);
  // The wait for readers took 20 s.
  ASSERT_TRUE(acu.wait_exited(std::chrono::seconds(10)));
  EXPECT_EQ(exit_status(acu), 0) << "a stop request, not a failed wait for readers (status 1)";
}

TEST(AcuProcess, RestartMidRunFindsQuickStoppedDrivesAndBringsThemBack) {
  AcuBench bench;
  bench.run_until(1005 * kMs);
  ASSERT_EQ(bench.latest().state, zenith_acu_kStateHolding);
  EXPECT_EQ(bench.stop_acu(SIGKILL), 128 + SIGKILL);
  bench.run_for(300 * kMs);  // RPDO timeout (100 ms): the drives quick-stop by themselves
  const auto& truth = bench.truth();
  ASSERT_FALSE(truth.empty());
  for (int leg = 0; leg < 3; ++leg) {
    EXPECT_NE(truth.back().drives[leg].statusword & 0x27, 0x27)
        << "leg " << leg << " still enabled";
  }
  const std::size_t before = bench.telemetry().size();
  bench.wait_for_clients(2);  // the daemon has seen the old ACU go
  bench.start_acu();
  bench.wait_for_clients(3);
  bench.run_for(2 * kS);
  const auto& t = bench.telemetry();
  ASSERT_GT(t.size(), before + 100);
  EXPECT_EQ(t.back().state, zenith_acu_kStateHolding);
  EXPECT_EQ(t.back().faults, 0u);
  for (int leg = 0; leg < 3; ++leg) EXPECT_EQ(t.back().drive_state[leg], kOperationEnabled);
}

TEST(AcuProcess, CommandsAreRejectedWithTheirReason) {
  AcuBench bench;
  bench.run_until(1005 * kMs);
  ASSERT_EQ(bench.latest().state, zenith_acu_kStateHolding);
  const auto nan = bench.command(zenith_acu_kCommandPointTo, 0, std::nan(""), 45.0);
  EXPECT_EQ(nan.result, zenith_acu_kAckRejected);
  EXPECT_NE(std::string(nan.reason).find("finite"), std::string::npos) << nan.reason;
  const auto below = bench.command(zenith_acu_kCommandPointTo, 0, 10.0, -5.0);
  EXPECT_EQ(below.result, zenith_acu_kAckRejected) << below.reason;
  const auto kind = bench.command(42, 0);
  EXPECT_EQ(kind.result, zenith_acu_kAckRejected);
  EXPECT_NE(std::string(kind.reason).find("kind"), std::string::npos) << kind.reason;
  const auto times = bench.command(zenith_acu_kCommandProgramTrack, 0, 0, 0, 1,
                                   {{3 * kS, 10.0, 60.0}, {2 * kS, 11.0, 60.0}});
  EXPECT_EQ(times.result, zenith_acu_kAckRejected) << times.reason;
  const auto reset = bench.command(zenith_acu_kCommandFaultReset, 0);
  EXPECT_EQ(reset.result, zenith_acu_kAckAccepted);
  bench.run_for(30 * kMs);
  const auto final_reset = bench.wait_ack(reset.command_seq, true);
  EXPECT_EQ(final_reset.result, zenith_acu_kAckRefused);
  EXPECT_NE(std::string(final_reset.reason).find("no fault"), std::string::npos)
      << final_reset.reason;
  EXPECT_EQ(bench.latest().state, zenith_acu_kStateHolding);
}

TEST(AcuProcess, StowModeSwitchStopAndEnableOverDds) {
  // Ideal geometry: the truth check below is about the loop, not about assembly errors the
  // upper encoders cannot see (a boresight offset of the reflector).
  BenchOptions options;
  options.plant_yaml = plant_yaml_ideal_geometry();
  AcuBench bench(options);
  bench.run_until(1005 * kMs);
  ASSERT_EQ(bench.latest().state, zenith_acu_kStateHolding);
  // Away from the stow pointing first, then stow (mount zenith by default).
  ASSERT_EQ(bench.command(zenith_acu_kCommandPointTo, 1100 * kMs, 120.0, 60.0).result,
            zenith_acu_kAckAccepted);
  bench.run_until(9005 * kMs);
  ASSERT_EQ(bench.latest().state, zenith_acu_kStateHolding);
  ASSERT_EQ(bench.command(zenith_acu_kCommandStow, 9100 * kMs).result, zenith_acu_kAckAccepted);
  bench.run_until(19005 * kMs);
  EXPECT_EQ(bench.latest().state, zenith_acu_kStateHolding);
  EXPECT_NEAR(bench.latest().commanded_el_deg, 90.0, 1e-6);
  EXPECT_LT(pointing_error(bench, 18 * kS, 19 * kS).max_deg, 0.02);

  // Workspace → joint while holding: bumpless, no target steps beyond the holding noise.
  ASSERT_EQ(bench.command(zenith_acu_kCommandMode, 19100 * kMs, 0, 0, 0).result,
            zenith_acu_kAckAccepted);
  bench.run_until(21005 * kMs);
  EXPECT_EQ(bench.latest().mode, 0);
  double max_step_rad = 0;
  const zenith_acu_AcuTelemetry* previous = nullptr;
  for (const auto& t : bench.telemetry()) {
    if (t.t_ns < 19 * kS) continue;
    if (previous != nullptr) {
      for (int leg = 0; leg < 3; ++leg) {
        max_step_rad =
            std::max(max_step_rad, std::abs(t.target_rad[leg] - previous->target_rad[leg]));
      }
    }
    previous = &t;
  }
  EXPECT_LT(max_step_rad, ctl::deg_to_rad(0.002)) << "a target step at the mode switch";

  // Stop: hold, standstill, drives disabled; enable brings them back where they stand.
  ASSERT_EQ(bench.command(zenith_acu_kCommandStop, 21100 * kMs).result, zenith_acu_kAckAccepted);
  bench.run_until(24005 * kMs);
  EXPECT_EQ(bench.latest().state, zenith_acu_kStateStopped);
  for (int leg = 0; leg < 3; ++leg) EXPECT_NE(bench.latest().drive_state[leg], kOperationEnabled);
  const auto refused = bench.command(zenith_acu_kCommandPointTo, 24100 * kMs, 10.0, 60.0);
  EXPECT_EQ(refused.result, zenith_acu_kAckRejected) << "motion needs enabled drives";
  ASSERT_EQ(bench.command(zenith_acu_kCommandEnable, 24100 * kMs).result, zenith_acu_kAckAccepted);
  bench.run_until(25005 * kMs);
  EXPECT_EQ(bench.latest().state, zenith_acu_kStateHolding);
  for (int leg = 0; leg < 3; ++leg) EXPECT_EQ(bench.latest().drive_state[leg], kOperationEnabled);
}

// The tuning target's condition read literally: typical drive-side errors (backlash, compliance,
// friction, transmission error, homing), typical encoders, ideal geometry, no wind load. With the
// typical 5 m/s wind the figure is 0.0124° (OverheadPassThroughZenith/workspace, docs/acu.md).
TEST(AcuProcess, WorkspacePassWithoutWindIsWithinAHundredthOfADegree) {
  BenchOptions options;
  options.plant_yaml = plant_yaml_ideal_geometry() + "loads: {wind: {mean_speed_m_s: 0}}\n";
  options.acu_args = {"--mode", "workspace"};
  AcuBench bench(options);
  bench.run_until(1005 * kMs);
  ASSERT_EQ(bench.latest().state, zenith_acu_kStateHolding);
  ctl::OverheadPass pass;
  pass.culmination_ns = 40 * kS;
  std::vector<zenith_acu_TrackPoint> points;
  for (const auto& p : ctl::pass_table(pass, 10 * kS, 70 * kS, 1 * kS).points) {
    points.push_back({p.t_ns, ctl::rad_to_deg(p.site.az_rad), ctl::rad_to_deg(p.site.el_rad)});
  }
  ASSERT_EQ(
      bench.command(zenith_acu_kCommandProgramTrack, 1100 * kMs, 0, 0, 1, std::move(points)).result,
      zenith_acu_kAckAccepted);
  bench.run_until(70 * kS);
  const ErrorStats e = pointing_error(bench, 20 * kS, 60 * kS);
  ASSERT_GT(e.samples, 3900);
  EXPECT_LT(e.rms_deg, 0.01);
  std::printf("workspace pass, no wind: error rms %.5f deg max %.5f deg\n", e.rms_deg, e.max_deg);
}
