// The AcuCore state machine against the real plant (CANopen slaves and physics) in one process,
// in virtual time (in_process_plant.hpp): start-up, enable, commands by state, stop, encoder
// dropout, drive fault, shutdown, and no allocation in the cycle.
#include "controller/acu/acu_core.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <ios>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "can_frames/frames/nmt.hpp"
#include "can_frames/frames/pdo.hpp"
#include "controller/acu/test/in_process_plant.hpp"
#include "controller/config/acu_config.hpp"
#include "controller/control/site_frame.hpp"
#include "plant/core/plant_setup.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl {
namespace {

using plant::canopen::DriveState;
using testing::InProcessPlant;
using testing::kMs;
using testing::kSec;

constexpr int kCyclesPerSecond = 100;

double deg(double rad) { return rad * 180.0 / kPi; }
double angle_deg(const Vec3& a, const Vec3& b) {
  return deg(std::atan2(a.cross(b).norm(), a.dot(b)));
}

plant::PlantSetup plant_setup(std::string_view profile) {
  plant::PlantSetup s = plant::default_plant_setup();
  s.params = plant::profile(profile);
  return s;
}

/// The ACU core and the plant it runs, both from the defaults.
struct Bench {
  explicit Bench(const AcuConfig& acu = default_acu_config(), std::string_view profile = "ideal")
      : core(acu), plant(plant_setup(profile), core) {}

  /// Plant powered, core started, at the same instant (the bench starts them together).
  void boot() {
    plant.power_on();
    plant.start_core();
  }
  bool run_until_phase(AcuPhase phase, int max_cycles) {
    return plant.run_cycles_until([&] { return core.phase() == phase; }, max_cycles);
  }
  void boot_to_holding() {
    boot();
    ASSERT_TRUE(run_until_phase(AcuPhase::kHolding, kCyclesPerSecond))
        << "phase " << to_string(core.phase());
  }

  LoopCommand law(const Command& command) const {
    LoopCommand c;
    c.action = LoopAction::kLaw;
    c.prepared = ControlLaw::prepare(core.config().control, command, validation_state(core.phase()),
                                     core.sync_ns(), core.outputs().commanded.boresight);
    return c;
  }
  /// A law command as the DDS thread accepted it in an operational state (the ACU may have
  /// left that state since: the core must check again).
  LoopCommand law_accepted_when_operational(const Command& command) const {
    LoopCommand c;
    c.action = LoopAction::kLaw;
    c.prepared = ControlLaw::prepare(core.config().control, command, AcuState::kOperational,
                                     core.sync_ns(), core.outputs().commanded.boresight);
    return c;
  }
  /// Runs one cycle with the command; returns its result.
  CommandResult execute(LoopCommand command) {
    const std::optional<CommandResult> r = plant.cycle(&command);
    return r.value_or(CommandResult{CommandOutcome::kRefused, "not executed"});
  }
  CommandResult execute(LoopAction action) {
    LoopCommand c;
    c.action = action;
    return execute(std::move(c));
  }

  bool all_plant_drives(DriveState state) {
    for (int leg = 0; leg < 3; ++leg) {
      if (plant.drive(leg).drive_state() != state) return false;
    }
    return true;
  }
  double max_joint_speed_rad_s() {
    double v = 0.0;
    for (int leg = 0; leg < 3; ++leg) {
      v = std::max(v, std::abs(plant.model().physics().drive_truth(leg).joint_velocity_rad_s));
    }
    return v;
  }

  AcuCore core;
  InProcessPlant plant;
};

const PointToCommand kPointTo{SitePointing{deg_to_rad(30.0), deg_to_rad(75.0)}};

Vec3 mount_target(const AcuCore& core, const PointToCommand& command) {
  return mount_boresight_from_site(core.config().control.alignment, command.target);
}

/// Cycles until the phase is `phase` (at most max_cycles); how many that took, -1 if never.
int cycles_until(Bench& b, AcuPhase phase, int max_cycles) {
  for (int i = 0; i <= max_cycles; ++i) {
    if (b.core.phase() == phase) return i;
    b.plant.cycle();
  }
  return -1;
}

// ---- 1. boot --------------------------------------------------------------------------------

/// Boots and records the phases it went through (consecutive repeats folded); false unless it
/// reached holding within 1 s of virtual time.
bool boot_recording(Bench& b, std::vector<AcuPhase>& phases) {
  b.boot();
  phases = {b.core.phase()};
  const std::int64_t t_start = b.plant.now();
  while (b.core.phase() != AcuPhase::kHolding && b.plant.now() - t_start < 1 * kSec) {
    b.plant.cycle();
    if (b.core.phase() != phases.back()) phases.push_back(b.core.phase());
  }
  return b.core.phase() == AcuPhase::kHolding;
}

const std::vector<AcuPhase> kBootPhases{AcuPhase::kInit, AcuPhase::kStandby, AcuPhase::kHolding};

TEST(AcuCoreBoot, InitStandbyHoldingWithinOneSecondAndHoldingStaysPut) {
  Bench b;
  std::vector<AcuPhase> phases;
  ASSERT_TRUE(boot_recording(b, phases)) << "still " << to_string(b.core.phase());
  EXPECT_EQ(phases, kBootPhases);
  EXPECT_TRUE(b.core.master().all_drives_enabled());
  EXPECT_TRUE(b.all_plant_drives(DriveState::kOperationEnabled));
  EXPECT_EQ(b.core.faults(), 0u);

  const Vec3 at_holding = b.plant.true_boresight();
  double worst_deg = 0.0;
  for (int i = 0; i < 2 * kCyclesPerSecond; ++i) {
    b.plant.cycle();
    ASSERT_EQ(b.core.phase(), AcuPhase::kHolding) << "cycle " << i;
    worst_deg = std::max(worst_deg, angle_deg(at_holding, b.plant.true_boresight()));
  }
  EXPECT_LT(worst_deg, 0.005);
  EXPECT_EQ(b.plant.link_overflow, 0);
  EXPECT_EQ(b.plant.sink_overflow(), 0);
}

// The typical plant (drifting encoder clocks, noise, backlash, wind): the same start-up, and
// holding neither faults nor turns into tracking.
TEST(AcuCoreBoot, TypicalPlantBootsToAQuietHold) {
  Bench b(default_acu_config(), "typical");
  std::vector<AcuPhase> phases;
  ASSERT_TRUE(boot_recording(b, phases)) << "still " << to_string(b.core.phase());
  EXPECT_EQ(phases, kBootPhases);
  EXPECT_TRUE(b.all_plant_drives(DriveState::kOperationEnabled));
  for (int i = 0; i < 2 * kCyclesPerSecond; ++i) {
    b.plant.cycle();
    ASSERT_EQ(b.core.phase(), AcuPhase::kHolding)
        << "cycle " << i << ", faults 0x" << std::hex << b.core.faults();
  }
  EXPECT_EQ(b.core.counters().input_timeouts, 0u);
}

// ---- 2. enable_on_start = false -----------------------------------------------------------------

TEST(AcuCoreBoot, WithoutEnableOnStartStaysInStandbyUntilEnable) {
  AcuConfig config = default_acu_config();
  config.loop.enable_on_start = false;
  Bench b(config);
  b.boot();
  ASSERT_TRUE(b.run_until_phase(AcuPhase::kStandby, kCyclesPerSecond));
  b.plant.cycles(kCyclesPerSecond);  // a second more: nothing enables by itself
  EXPECT_EQ(b.core.phase(), AcuPhase::kStandby);
  EXPECT_FALSE(b.core.master().all_drives_enabled());
  EXPECT_TRUE(b.all_plant_drives(DriveState::kSwitchOnDisabled));

  const CommandResult enable = b.execute(LoopAction::kEnable);
  EXPECT_EQ(enable.outcome, CommandOutcome::kApplied) << enable.reason;
  ASSERT_TRUE(b.run_until_phase(AcuPhase::kHolding, kCyclesPerSecond))
      << "phase " << to_string(b.core.phase());
  EXPECT_TRUE(b.core.master().all_drives_enabled());
  EXPECT_TRUE(b.all_plant_drives(DriveState::kOperationEnabled));
}

// ---- 3. commands by state -------------------------------------------------------------------

TEST(AcuCoreCommands, PointToTracksThenHoldsOnTheTarget) {
  Bench b;
  b.boot_to_holding();
  const Vec3 target = mount_target(b.core, kPointTo);
  ASSERT_GT(angle_deg(b.plant.true_boresight(), target), 5.0) << "the slew must be a real one";

  LoopCommand point = b.law(kPointTo);
  ASSERT_TRUE(point.prepared.result.accepted) << point.prepared.result.reason;
  const CommandResult r = b.execute(std::move(point));
  ASSERT_EQ(r.outcome, CommandOutcome::kApplied) << r.reason;
  ASSERT_GE(cycles_until(b, AcuPhase::kTracking, 3), 0) << to_string(b.core.phase());

  const int slew_cycles = cycles_until(b, AcuPhase::kHolding, 20 * kCyclesPerSecond);
  ASSERT_GE(slew_cycles, 0) << "phase " << to_string(b.core.phase());
  EXPECT_GT(slew_cycles, kCyclesPerSecond / 2);  // it moved for a while, not a single step
  b.plant.cycles(kCyclesPerSecond);              // settle
  EXPECT_EQ(b.core.phase(), AcuPhase::kHolding);
  EXPECT_LT(angle_deg(b.plant.true_boresight(), target), 0.01);
  EXPECT_EQ(b.core.faults(), 0u);
}

TEST(AcuCoreCommands, LawCommandRefusedInStandby) {
  AcuConfig config = default_acu_config();
  config.loop.enable_on_start = false;
  Bench b(config);
  b.boot();
  ASSERT_TRUE(b.run_until_phase(AcuPhase::kStandby, kCyclesPerSecond));

  // The validator already refuses it in standby...
  EXPECT_FALSE(b.law(kPointTo).prepared.result.accepted);
  // ...and the core refuses one that was accepted while operational.
  const std::uint64_t refused = b.core.counters().commands_refused;
  const CommandResult r = b.execute(b.law_accepted_when_operational(kPointTo));
  EXPECT_EQ(r.outcome, CommandOutcome::kRefused);
  EXPECT_NE(std::string_view(r.reason), "");
  EXPECT_EQ(b.core.counters().commands_refused, refused + 1);
  b.plant.cycles(10);
  EXPECT_EQ(b.core.phase(), AcuPhase::kStandby);
  EXPECT_TRUE(b.all_plant_drives(DriveState::kSwitchOnDisabled));
}

// ---- 4. stop --------------------------------------------------------------------------------

TEST(AcuCoreStop, StopWhileTrackingDisablesAtRestThenEnableHolds) {
  Bench b;
  b.boot_to_holding();
  ASSERT_EQ(b.execute(b.law(kPointTo)).outcome, CommandOutcome::kApplied);
  ASSERT_GE(cycles_until(b, AcuPhase::kTracking, 3), 0);
  b.plant.cycles(kCyclesPerSecond / 2);  // well into the slew
  ASSERT_EQ(b.core.phase(), AcuPhase::kTracking);
  ASSERT_GT(b.max_joint_speed_rad_s(), 1e-3) << "the mount must be moving when stopped";

  const CommandResult stop = b.execute(LoopAction::kStop);
  ASSERT_EQ(stop.outcome, CommandOutcome::kApplied) << stop.reason;
  ASSERT_GE(cycles_until(b, AcuPhase::kStopped, 5 * kCyclesPerSecond), 0)
      << "phase " << to_string(b.core.phase());
  b.plant.cycles(5);  // the last RPDOs and statuswords
  EXPECT_TRUE(b.all_plant_drives(DriveState::kSwitchOnDisabled));
  EXPECT_FALSE(b.core.master().all_drives_enabled());
  EXPECT_EQ(b.core.faults(), 0u);

  // At rest, and it stays there with the drives off (brakes on).
  EXPECT_LT(b.max_joint_speed_rad_s(), 1e-4);
  const Vec3 stopped_at = b.plant.true_boresight();
  b.plant.cycles(kCyclesPerSecond / 2);
  EXPECT_LT(angle_deg(stopped_at, b.plant.true_boresight()), 0.005);
  EXPECT_GT(angle_deg(stopped_at, mount_target(b.core, kPointTo)), 1.0)
      << "stopped on the way, not at the target";

  // A law command is refused while stopped.
  const CommandResult refused = b.execute(b.law_accepted_when_operational(kPointTo));
  EXPECT_EQ(refused.outcome, CommandOutcome::kRefused);
  EXPECT_NE(std::string_view(refused.reason), "");
  EXPECT_EQ(b.core.phase(), AcuPhase::kStopped);

  const CommandResult enable = b.execute(LoopAction::kEnable);
  ASSERT_EQ(enable.outcome, CommandOutcome::kApplied) << enable.reason;
  ASSERT_GE(cycles_until(b, AcuPhase::kHolding, kCyclesPerSecond), 0)
      << "phase " << to_string(b.core.phase());
  EXPECT_TRUE(b.all_plant_drives(DriveState::kOperationEnabled));
  // Enabling holds where the mount stopped.
  b.plant.cycles(kCyclesPerSecond / 2);
  EXPECT_LT(angle_deg(stopped_at, b.plant.true_boresight()), 0.005);
}

// ---- 5. encoder dropout ---------------------------------------------------------------------

TEST(AcuCoreFaults, EncoderDropoutHoldsFrozenTargetsAndFaultResetRecovers) {
  Bench b;
  b.boot_to_holding();
  ASSERT_EQ(b.execute(b.law(kPointTo)).outcome, CommandOutcome::kApplied);
  b.plant.cycles(kCyclesPerSecond / 2);
  ASSERT_EQ(b.core.phase(), AcuPhase::kTracking);

  constexpr int kLeg = 1;
  const auto frame_in_last_cycle = [&] {
    return b.core.master().inputs().encoder(kLeg).clock.in_last_cycle > 0;
  };
  ASSERT_TRUE(frame_in_last_cycle());
  b.plant.set_encoder_dropout(kLeg, true);

  // Count from the first cycle that ended without that encoder's frame.
  int missing = 0;
  for (int i = 0; i < 10 && b.core.phase() != AcuPhase::kFault; ++i) {
    b.plant.cycle();
    if (!frame_in_last_cycle()) ++missing;
  }
  ASSERT_EQ(b.core.phase(), AcuPhase::kFault);
  EXPECT_GE(missing, 1);
  EXPECT_LE(missing, 3);
  EXPECT_NE(b.core.faults() & fault_bit(FaultCode::kEncoderFramesMissing), 0u);
  EXPECT_EQ(b.core.reaction(), Reaction::kHold);

  // Frozen: from the SYNC after the fault the drives latch the same targets every cycle (while
  // the reference goes on moving), and the drives stay enabled.
  b.plant.cycle();
  std::array<double, 3> frozen{};
  for (int leg = 0; leg < 3; ++leg) frozen[leg] = b.plant.latched_target_rad(leg);
  const Vec3 reference_before = b.core.outputs().commanded.boresight;
  for (int k = 0; k < 3; ++k) {
    b.plant.cycle();
    ASSERT_EQ(b.core.phase(), AcuPhase::kFault);
    for (int leg = 0; leg < 3; ++leg) {
      EXPECT_EQ(b.plant.latched_target_rad(leg), frozen[leg]) << "leg " << leg << " cycle " << k;
    }
  }
  EXPECT_GT(angle_deg(reference_before, b.core.outputs().commanded.boresight), 1e-3)
      << "the reference kept moving, so frozen targets are the supervisor's doing";
  EXPECT_TRUE(b.all_plant_drives(DriveState::kOperationEnabled));
  EXPECT_EQ(b.core.faults() & fault_bit(FaultCode::kEncoderLost), 0u) << "restore sooner";

  b.plant.set_encoder_dropout(kLeg, false);
  ASSERT_TRUE(b.plant.run_cycles_until(frame_in_last_cycle, 3));
  b.plant.cycles(2);  // fresh β on every leg: the consistency check has an estimate
  const CommandResult reset = b.execute(LoopAction::kFaultReset);
  ASSERT_EQ(reset.outcome, CommandOutcome::kApplied) << reset.reason;
  ASSERT_GE(cycles_until(b, AcuPhase::kHolding, kCyclesPerSecond), 0)
      << "phase " << to_string(b.core.phase());
  EXPECT_EQ(b.core.faults(), 0u);
  b.plant.cycles(kCyclesPerSecond / 2);
  EXPECT_EQ(b.core.phase(), AcuPhase::kHolding);
  EXPECT_LT(b.max_joint_speed_rad_s(), 1e-3);
}

// ---- 6. drive fault -------------------------------------------------------------------------

/// Holding, then an over-current fault in drive 1 (leg 0).
void fault_drive(Bench& b) {
  b.boot_to_holding();
  b.plant.cycles(10);
  b.plant.idle_until(b.plant.last_sync_ns() + 5 * kMs);  // between two cycles
  b.plant.inject_drive_fault(0, 0x2310);
  ASSERT_GE(cycles_until(b, AcuPhase::kFault, 3), 0) << "phase " << to_string(b.core.phase());
}

TEST(AcuCoreFaults, DriveFaultDisablesEveryDrive) {
  Bench b;
  fault_drive(b);
  const std::uint32_t drive_bits =
      fault_bit(FaultCode::kDriveFault) | fault_bit(FaultCode::kEmcyError);
  EXPECT_NE(b.core.faults() & drive_bits, 0u);
  EXPECT_EQ(b.core.reaction(), Reaction::kDisable);
  b.plant.cycles(kCyclesPerSecond / 2);
  EXPECT_EQ(b.core.phase(), AcuPhase::kFault);
  EXPECT_EQ(b.plant.drive(0).drive_state(), DriveState::kFault);
  EXPECT_TRUE(b.core.master().drive(0).power_off());
  EXPECT_FALSE(b.core.master().all_drives_enabled());
  // The healthy drives are disabled too.
  for (int leg = 1; leg < 3; ++leg) {
    EXPECT_EQ(b.plant.drive(leg).drive_state(), DriveState::kSwitchOnDisabled) << "leg " << leg;
  }
  // Nothing to reset outside a fault; a second reset while one runs is refused.
  Bench healthy;
  healthy.boot_to_holding();
  EXPECT_EQ(healthy.execute(LoopAction::kFaultReset).outcome, CommandOutcome::kRefused);
}

// The fault latches in the drive until the master's CiA 402 fault reset; the ACU's fault reset
// sends it first (through the enable sequence) and asks the supervisor once the drives are up.
TEST(AcuCoreFaults, DriveFaultResetRecoversToHolding) {
  Bench b;
  fault_drive(b);
  b.plant.cycles(kCyclesPerSecond / 2);  // the plant's cause is over; the drive still latches
  const CommandResult reset = b.execute(LoopAction::kFaultReset);
  ASSERT_EQ(reset.outcome, CommandOutcome::kApplied) << reset.reason;
  EXPECT_EQ(b.execute(LoopAction::kFaultReset).outcome, CommandOutcome::kRefused)
      << "a reset is already running";
  ASSERT_GE(cycles_until(b, AcuPhase::kHolding, 2 * kCyclesPerSecond), 0)
      << "phase " << to_string(b.core.phase()) << ", reset: " << b.core.last_reset_failure();
  EXPECT_EQ(b.core.faults(), 0u);
  EXPECT_TRUE(b.all_plant_drives(DriveState::kOperationEnabled));
  b.plant.cycles(kCyclesPerSecond / 2);
  EXPECT_EQ(b.core.phase(), AcuPhase::kHolding);
  EXPECT_LT(b.max_joint_speed_rad_s(), 1e-3);
}

// A reset while the cause persists leaves the faults latched and says why.
TEST(AcuCoreFaults, ResetWhileAnEncoderIsStillSilentKeepsTheFault) {
  Bench b;
  b.boot_to_holding();
  b.plant.set_encoder_dropout(2, true);
  ASSERT_GE(cycles_until(b, AcuPhase::kFault, 10), 0);
  ASSERT_EQ(b.execute(LoopAction::kFaultReset).outcome, CommandOutcome::kApplied);
  b.plant.cycles(3 * kCyclesPerSecond);
  EXPECT_EQ(b.core.phase(), AcuPhase::kFault);
  EXPECT_FALSE(b.core.fault_reset_pending());
  EXPECT_STREQ(b.core.last_reset_failure(), to_string(ResetOutcome::kEncoderMissing).data());
  EXPECT_NE(b.core.faults() & fault_bit(FaultCode::kEncoderFramesMissing), 0u);
}

// A stop during a fault disables the drives but clears nothing: enable stays refused until a
// fault reset.
TEST(AcuCoreFaults, StopDuringAFaultDisablesAndKeepsItLatched) {
  Bench b;
  b.boot_to_holding();
  b.plant.set_encoder_dropout(0, true);
  ASSERT_GE(cycles_until(b, AcuPhase::kFault, 10), 0);
  ASSERT_EQ(b.core.reaction(), Reaction::kHold);
  ASSERT_EQ(b.execute(LoopAction::kStop).outcome, CommandOutcome::kApplied);
  b.plant.cycles(kCyclesPerSecond);
  EXPECT_EQ(b.core.phase(), AcuPhase::kFault);
  EXPECT_TRUE(b.all_plant_drives(DriveState::kSwitchOnDisabled));
  EXPECT_EQ(b.execute(LoopAction::kEnable).outcome, CommandOutcome::kRefused);
  b.plant.set_encoder_dropout(0, false);
  b.plant.cycles(3);
  ASSERT_EQ(b.execute(LoopAction::kFaultReset).outcome, CommandOutcome::kApplied);
  ASSERT_GE(cycles_until(b, AcuPhase::kHolding, 2 * kCyclesPerSecond), 0)
      << "reset: " << b.core.last_reset_failure();
  EXPECT_TRUE(b.all_plant_drives(DriveState::kOperationEnabled));
}

// ---- 6b. another master ----------------------------------------------------------------------

/// A frame on drive 1's RPDO1 COB-ID (0x201) that the core did not send, to the drives and the
/// core alike, as another node on the bus: enable operation with a target 30° away.
void foreign_rpdo(Bench& b) {
  const auto& scaling = b.core.config().canopen.can.drive;
  const std::int32_t far_pu =
      can::drive_rad_to_pu(scaling, b.core.inputs().alpha_actual_rad[0] + deg_to_rad(30.0));
  const can::CanFrame f = can::encode(can::DriveCommand{1, 0x0F, far_pu});
  (void)b.plant.core_output().send(f);
  b.core.on_frame({f, b.plant.now(), false}, b.plant.core_output());
}

TEST(AcuCoreFaults, ForeignRpdoDisablesStopsTheDriveNodesAndBlocksTheResetWhileHeard) {
  Bench b;
  b.boot_to_holding();
  b.plant.core_allocations = 0;
  foreign_rpdo(b);
  b.plant.cycle();
  ASSERT_EQ(b.core.phase(), AcuPhase::kFault);
  EXPECT_NE(b.core.faults() & kFaultForeignRpdo, 0u);
  EXPECT_EQ(b.core.reaction(), Reaction::kDisable);
  EXPECT_EQ(b.core.master().foreign_rpdos().last_cob_id, 0x201u);
  EXPECT_TRUE(b.core.master().drives_isolated());
  b.plant.cycles(5);
  for (int leg = 0; leg < 3; ++leg) {
    EXPECT_EQ(b.plant.drive(leg).drive_state(), DriveState::kSwitchOnDisabled) << "leg " << leg;
    EXPECT_EQ(b.plant.drive(leg).nmt_state(), can::NmtState::kStopped) << "leg " << leg;
  }
  // Still heard: no reset.
  foreign_rpdo(b);
  const CommandResult early = b.execute(LoopAction::kFaultReset);
  EXPECT_EQ(early.outcome, CommandOutcome::kRefused);
  EXPECT_NE(std::string_view(early.reason).find("RPDO"), std::string_view::npos) << early.reason;
  EXPECT_EQ(b.core.counters().input_timeouts, 0u) << "isolated drives are silent on purpose";
  // Quiet for a second: the reset starts the drive nodes, enables them and holds.
  b.plant.cycles(kCyclesPerSecond + 5);
  ASSERT_EQ(b.execute(LoopAction::kFaultReset).outcome, CommandOutcome::kApplied);
  ASSERT_GE(cycles_until(b, AcuPhase::kHolding, 2 * kCyclesPerSecond), 0)
      << "phase " << to_string(b.core.phase()) << ", reset: " << b.core.last_reset_failure();
  EXPECT_EQ(b.core.faults(), 0u);
  EXPECT_FALSE(b.core.master().drives_isolated());
  EXPECT_TRUE(b.all_plant_drives(DriveState::kOperationEnabled));
  EXPECT_EQ(b.plant.core_allocations, 0) << "the reaction and the recovery allocate";
}

// ---- 7. shutdown ----------------------------------------------------------------------------

TEST(AcuCoreShutdown, WhileHoldingDisablesAndLeavesNodesPreOperational) {
  Bench b;
  b.boot_to_holding();
  b.plant.cycles(10);
  b.core.request_shutdown(b.plant.now(), b.plant.core_output());
  EXPECT_TRUE(b.core.shutdown_requested());
  const std::int64_t t_request = b.plant.now();
  ASSERT_TRUE(b.plant.run_cycles_until([&] { return b.core.shut_down(); }, 3 * kCyclesPerSecond))
      << "master " << canopen::to_string(b.core.master().state());
  EXPECT_LE(b.plant.now() - t_request, 3 * kSec);
  EXPECT_EQ(b.core.phase(), AcuPhase::kStopped);
  b.plant.idle_until(b.plant.now() + 50 * kMs);  // the last frames reach the plant
  EXPECT_TRUE(b.all_plant_drives(DriveState::kSwitchOnDisabled));
  for (int leg = 0; leg < 3; ++leg) {
    EXPECT_EQ(b.plant.drive(leg).nmt_state(), can::NmtState::kPreOperational) << "drive " << leg;
    EXPECT_EQ(b.plant.encoder(leg).nmt_state(), can::NmtState::kPreOperational)
        << "encoder " << leg;
  }
  EXPECT_LT(b.max_joint_speed_rad_s(), 1e-4);
}

// ---- 8. allocation --------------------------------------------------------------------------

TEST(AcuCoreAllocation, FiveHundredCyclesAllocateNothing) {
  Bench b;
  b.boot_to_holding();
  // A slew, so that the cycles run the moving law too (the command is prepared outside: that
  // part allocates by design).
  LoopCommand point = b.law(kPointTo);
  b.plant.core_allocations = 0;
  const long before = zenith::testing::allocation_count();
  (void)b.plant.cycle(&point);
  for (int i = 0; i < 499; ++i) b.plant.cycle();
  const long whole = zenith::testing::allocation_count() - before;
  EXPECT_EQ(b.plant.core_allocations, 0);
  EXPECT_EQ(whole, 0) << "core, plant and link together";
  EXPECT_EQ(b.core.counters().commands_applied, 1u);
  EXPECT_NE(b.core.phase(), AcuPhase::kFault);
}

}  // namespace
}  // namespace zenith::ctl
