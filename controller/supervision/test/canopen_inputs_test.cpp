// The supervision fed from the CANopen master against the real plant.
#include <gtest/gtest.h>

#include "controller/canopen/test/plant_rig.hpp"
#include "controller/supervision/canopen_inputs.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl {
namespace {

using canopen::testing::Rig;

struct Loop {
  Rig rig;
  Supervisor sup;
  SupervisionInputs in;
  long allocations = 0;  ///< made by fill_from_master and step
  Reaction cycle(int n = 1) {
    for (int i = 0; i < n; ++i) {
      rig.cycle();
      const long before = zenith::testing::allocation_count();
      fill_from_master(*rig.master, can::DriveScaling{}, in);
      in.t_ns = rig.t_ns;
      sup.step(in);
      allocations += zenith::testing::allocation_count() - before;
    }
    return sup.reaction();
  }
};

TEST(SupervisionFromMaster, DriveStatesMapToHealth) {
  using S = canopen::DriveState;
  EXPECT_EQ(drive_health(S::kUnknown), DriveHealth::kUnknown);
  EXPECT_EQ(drive_health(S::kOperationEnabled), DriveHealth::kHealthy);
  EXPECT_EQ(drive_health(S::kSwitchOnDisabled), DriveHealth::kHealthy);
  EXPECT_EQ(drive_health(S::kFault), DriveHealth::kFault);
  EXPECT_EQ(drive_health(S::kFaultReactionActive), DriveHealth::kFault);
  EXPECT_EQ(drive_health(S::kInvalid), DriveHealth::kFault);
}

TEST(SupervisionFromMaster, HealthyNetworkThenEncoderSilenceThenEmcy) {
  Loop loop;
  loop.rig.startup_and_enable();
  EXPECT_EQ(loop.cycle(20), Reaction::kNone);
  EXPECT_EQ(loop.sup.fault_reset(), ResetOutcome::kAccepted);

  loop.rig.encoders[2]->set_pdo_silent(true);
  ASSERT_EQ(loop.cycle(4), Reaction::kHold);
  EXPECT_EQ(loop.sup.record(FaultCode::kEncoderFramesMissing).sources, 0b100);
  EXPECT_EQ(loop.sup.fault_reset(), ResetOutcome::kEncoderMissing);
  loop.rig.encoders[2]->set_pdo_silent(false);
  loop.cycle(2);
  EXPECT_EQ(loop.sup.fault_reset(), ResetOutcome::kAccepted);

  loop.rig.encoders[0]->raise_error(0x5010, loop.rig.bus.now(), loop.rig.bus.node_sink(0), {});
  EXPECT_EQ(loop.cycle(), Reaction::kDisable);
  EXPECT_EQ(loop.sup.record(FaultCode::kEmcyError).sources, 1u << canopen::encoder_slot(0));
  EXPECT_EQ(loop.sup.fault_reset(), ResetOutcome::kEmcyActive);
  EXPECT_EQ(loop.allocations, 0);
}

}  // namespace
}  // namespace zenith::ctl
