// ACU-core mutants (controller/acu/acu_core.cpp) against the real plant in one process
// (in_process_plant.hpp): the encoder inputs as the law receives them, and the fault reaction.
#include <gtest/gtest.h>

#include <string_view>

#include "controller/acu/acu_core.hpp"
#include "controller/acu/test/in_process_plant.hpp"
#include "controller/config/acu_config.hpp"
#include "controller/control/site_frame.hpp"
#include "controller/mutation/mutant.hpp"
#include "plant/core/plant_setup.hpp"

namespace zenith::ctl {
namespace {

using plant::canopen::DriveState;
using testing::InProcessPlant;
using testing::kMs;

struct Bench {
  Bench() : core(default_acu_config()), plant(setup(), core) {}
  static plant::PlantSetup setup() {
    plant::PlantSetup s = plant::default_plant_setup();
    s.params = plant::profile("ideal");
    return s;
  }
  void boot_to_holding() {
    plant.power_on();
    plant.start_core();
    ASSERT_TRUE(plant.run_cycles_until([&] { return core.phase() == AcuPhase::kHolding; }, 100))
        << to_string(core.phase());
  }
  /// Slews away from zenith, where the three β differ.
  void point_away() {
    LoopCommand c;
    c.action = LoopAction::kLaw;
    c.prepared = ControlLaw::prepare(
        core.config().control, PointToCommand{{deg_to_rad(30.0), deg_to_rad(75.0)}},
        validation_state(core.phase()), core.sync_ns(), core.outputs().commanded.boresight);
    ASSERT_TRUE(plant.cycle(&c).has_value());
    plant.cycles(300);
  }
  /// β of a leg as the master decodes it, at the middle of the count (as the core reads it).
  double decoded_rad(int leg) const {
    const double half_lsb =
        kPi / static_cast<double>(core.config().canopen.can.encoders[leg].counts_per_rev);
    return core.master().encoder_beta_rad(leg) + half_lsb;
  }
  bool drives_enabled(int from_leg) {
    for (int leg = from_leg; leg < 3; ++leg) {
      if (plant.drive(leg).drive_state() != DriveState::kOperationEnabled) return false;
    }
    return true;
  }

  AcuCore core;
  InProcessPlant plant;
};

TEST(AcuCoreMutants, NoneReadsEachEncoderIntoItsOwnLeg) {
  Bench b;
  b.boot_to_holding();
  b.point_away();
  for (int leg = 0; leg < 3; ++leg) {
    EXPECT_EQ(b.core.inputs().beta[leg].beta_rad, b.decoded_rad(leg)) << "leg " << leg;
  }
  ASSERT_GT(std::abs(b.decoded_rad(0) - b.decoded_rad(1)), 1e-3) << "the legs differ here";
}

TEST(AcuCoreMutants, EncodersSwappedGivesLegsOneAndTwoEachOthersSample) {
  ScopedMutant mutant(Mutant::kEncodersSwapped);
  Bench b;
  b.boot_to_holding();  // at zenith every β is the same: the swap shows only away from it
  b.point_away();
  b.plant.cycle();
  const auto& in = b.core.inputs().beta;
  const auto& pdo = b.core.master().inputs();
  EXPECT_EQ(in[0].beta_rad, b.decoded_rad(1));
  EXPECT_EQ(in[1].beta_rad, b.decoded_rad(0));
  EXPECT_EQ(in[2].beta_rad, b.decoded_rad(2));
  EXPECT_EQ(in[0].receive_ns, pdo.encoder(1).clock.t_ns);
  EXPECT_EQ(in[1].receive_ns, pdo.encoder(0).clock.t_ns);
  ASSERT_GT(std::abs(b.decoded_rad(0) - b.decoded_rad(1)), 1e-3);
}

TEST(AcuCoreMutants, EncoderSignNegatesEncoderThree) {
  ScopedMutant mutant(Mutant::kEncoderSign);
  Bench b;
  b.plant.power_on();
  b.plant.start_core();
  b.plant.cycles(60);
  const double half_lsb =
      kPi / static_cast<double>(b.core.config().canopen.can.encoders[2].counts_per_rev);
  const double beta3 = b.core.master().encoder_beta_rad(2);
  ASSERT_GT(beta3, 0.3) << "an encoder frame arrived";
  EXPECT_EQ(b.core.inputs().beta[2].beta_rad, -beta3 + half_lsb);
  EXPECT_EQ(b.core.inputs().beta[0].beta_rad, b.decoded_rad(0));
  EXPECT_EQ(b.core.inputs().beta[1].beta_rad, b.decoded_rad(1));
}

/// Holding, then an over-current fault in drive 1 (leg 0), as acu_core_test does.
void fault_drive(Bench& b) {
  b.boot_to_holding();
  b.plant.cycles(10);
  b.plant.idle_until(b.plant.last_sync_ns() + 5 * kMs);
  b.plant.inject_drive_fault(0, 0x2310);
  b.plant.cycles(50);
}

TEST(AcuCoreMutants, FaultNoStopReportsTheFaultButKeepsTheDrivesRunning) {
  {
    Bench right;
    fault_drive(right);
    ASSERT_EQ(right.core.phase(), AcuPhase::kFault);
    ASSERT_FALSE(right.drives_enabled(1)) << "the reaction disables the healthy drives";
  }
  ScopedMutant mutant(Mutant::kFaultNoStop);
  Bench b;
  fault_drive(b);
  EXPECT_EQ(b.core.phase(), AcuPhase::kFault);
  EXPECT_NE(b.core.faults() & fault_bit(FaultCode::kDriveFault), 0u);
  EXPECT_EQ(b.core.reaction(), Reaction::kDisable) << "reported";
  EXPECT_TRUE(b.drives_enabled(1)) << "not applied";
  EXPECT_TRUE(b.core.target_sent()[1] && b.core.target_sent()[2]);
}

TEST(AcuCoreMutants, FaultNoStopSendsTheLawsTargetsInsteadOfFrozenOnes) {
  ScopedMutant mutant(Mutant::kFaultNoStop);
  Bench b;
  b.boot_to_holding();
  LoopCommand c;
  c.action = LoopAction::kLaw;
  c.prepared = ControlLaw::prepare(
      b.core.config().control, PointToCommand{{deg_to_rad(30.0), deg_to_rad(75.0)}},
      validation_state(b.core.phase()), b.core.sync_ns(), b.core.outputs().commanded.boresight);
  ASSERT_TRUE(b.plant.cycle(&c).has_value());
  b.plant.cycles(50);
  b.plant.set_encoder_dropout(1, true);
  b.plant.cycles(10);
  ASSERT_EQ(b.core.phase(), AcuPhase::kFault);
  ASSERT_EQ(b.core.reaction(), Reaction::kQuickStop);  // frames missing, then lost
  for (int k = 0; k < 5; ++k) {
    b.plant.cycle();
    for (int leg = 0; leg < 3; ++leg) {
      EXPECT_EQ(b.core.sent_target_rad()[leg], b.core.outputs().target_rad[leg]) << leg;
    }
  }
  EXPECT_TRUE(b.drives_enabled(0));
}

}  // namespace
}  // namespace zenith::ctl
