// The fault inputs: a rain fade's ramp and its added sky noise, a blockage's deep drop and the
// loss of lock it causes, an interfering carrier (level up, C/(N0 + I0) down, the flag), a forced
// loss of lock and the reacquisition after it.
#include <gtest/gtest.h>

#include <cmath>

#include "plant/rf/test/receiver_rig.hpp"

namespace zenith::plant::rf {
namespace {

using testing::ReceiverRig;
using testing::still_config;

constexpr std::int64_t kMs = 1'000'000;

RfConfig quiet_config() {
  RfConfig c = still_config();
  c.receiver.cn0_dbhz = 70.0;
  c.receiver.averaging_time_ms = 100;
  c.receiver.latency_ms = 5;
  return c;
}

TEST(ReceiverFaults, RainFadeRampsAndRaisesTheNoise) {
  const RfConfig c = quiet_config();
  ReceiverRig rig(c);
  rig.run_to(1000 * kMs);
  rig.model.set_fade(2000 * kMs, 6.0, 10'000 * kMs);
  rig.run_to(2000 * kMs);
  EXPECT_EQ(rig.model.truth().fade_db, 0.0);
  rig.run_to(7000 * kMs);
  EXPECT_NEAR(rig.model.truth().fade_db, 3.0, 1e-12);  // half way up the ramp
  rig.run_to(13'000 * kMs);
  const RfTruth& t = rig.model.truth();
  EXPECT_EQ(t.fade_db, 6.0);
  EXPECT_NEAR(t.level_dbm, -76.0, 1e-9);
  // 275 K of rain at 6 dB adds 275 (1 − 10^−0.6) = 206 K to 150 K: 3.75 dB more noise.
  const double noise_rise = 10 * std::log10(1 + 275.0 / 150.0 * (1 - std::pow(10.0, -0.6)));
  EXPECT_NEAR(t.cn0_dbhz, 70.0 - 6.0 - noise_rise, 1e-9);
  const canopen::ReceiverReading r = rig.model.reading_at(13'000 * kMs);
  EXPECT_NEAR(r.level_dbm, -76.0, 0.05);
  EXPECT_NEAR(r.cn0_dbhz, 70.0 - 6.0 - noise_rise, 1e-9);
  EXPECT_TRUE(r.level_valid);
  // Ending it ramps back from where it is.
  rig.model.set_fade(14'000 * kMs, 0.0, 2000 * kMs);
  rig.run_to(15'000 * kMs);
  EXPECT_NEAR(rig.model.truth().fade_db, 3.0, 1e-12);
  rig.run_to(16'000 * kMs);
  EXPECT_EQ(rig.model.truth().fade_db, 0.0);
}

TEST(ReceiverFaults, BlockageDropsDeepAndLosesLock) {
  RfConfig c = quiet_config();
  c.receiver.reacquisition_ms = 300;
  ReceiverRig rig(c);
  rig.run_to(1000 * kMs);
  ASSERT_TRUE(rig.model.truth().locked);
  rig.model.set_blockage_db(35.0);  // 70 − 35 = 35 dB-Hz < 40
  rig.run_to(1001 * kMs);
  EXPECT_FALSE(rig.model.truth().locked);
  EXPECT_EQ(rig.model.truth().blockage_db, 35.0);
  EXPECT_NEAR(rig.model.truth().level_dbm, -105.0, 1e-9);
  rig.run_to(1500 * kMs);
  const canopen::ReceiverReading r = rig.model.reading_at(1500 * kMs);
  EXPECT_FALSE(r.locked);
  EXPECT_FALSE(r.level_valid);
  EXPECT_NEAR(r.level_dbm, -70.0 - 70.0 + 40.0, 1e-9);  // the noise floor
  // A partial blockage, above the threshold but under threshold + hysteresis: no relock.
  rig.model.set_blockage_db(28.5);
  rig.run_to(3000 * kMs);
  EXPECT_FALSE(rig.model.truth().locked);
  rig.model.set_blockage_db(0.0);
  rig.run_to(3001 * kMs + 299 * kMs);
  EXPECT_FALSE(rig.model.truth().locked);
  rig.run_to(3001 * kMs + 300 * kMs);
  EXPECT_TRUE(rig.model.truth().locked);
}

TEST(ReceiverFaults, InterferenceRaisesTheLevelAndLowersCOverNPlusI) {
  const RfConfig c = quiet_config();
  ReceiverRig rig(c);
  rig.run_to(1000 * kMs);
  EXPECT_FALSE(rig.model.reading_at(1000 * kMs).interference);
  rig.model.set_interference_db(-10.0);  // 10 dB under the beacon
  rig.run_to(2000 * kMs);
  canopen::ReceiverReading r = rig.model.reading_at(2000 * kMs);
  EXPECT_TRUE(r.interference);
  EXPECT_TRUE(rig.model.truth().interference);
  // Its I0 is noise to the detector too: the level scatters as at 50 dB-Hz.
  EXPECT_NEAR(r.level_dbm, -70.0 + 10 * std::log10(1.1),
              4 * ReceiverModel::level_sigma_db(50.0, 0.1));
  // I0 = I / B: 0.1 C / 10 kHz against N0 = C / 10^7 Hz: (N0 + I0) / N0 = 101.
  EXPECT_NEAR(r.cn0_dbhz, 70.0 - 10 * std::log10(101.0), 1e-9);
  EXPECT_TRUE(r.locked);
  // A carrier under the noise in the band is not seen.
  rig.model.set_interference_db(-40.0);  // I = N0 B / 10
  rig.run_to(3000 * kMs);
  EXPECT_FALSE(rig.model.reading_at(3000 * kMs).interference);
  rig.model.clear_interference();
  rig.run_to(4000 * kMs);
  r = rig.model.reading_at(4000 * kMs);
  EXPECT_NEAR(r.cn0_dbhz, 70.0, 1e-9);
  // Strong enough, it takes the lock.
  rig.model.set_interference_db(5.0);
  rig.run_to(4100 * kMs);
  EXPECT_FALSE(rig.model.truth().locked);
}

TEST(ReceiverFaults, ForcedUnlockAndReacquisition) {
  RfConfig c = quiet_config();
  c.receiver.reacquisition_ms = 800;
  ReceiverRig rig(c);
  rig.run_to(1000 * kMs);
  ASSERT_TRUE(rig.model.truth().locked);
  rig.model.set_forced_unlock(true);
  rig.run_to(1001 * kMs);
  EXPECT_FALSE(rig.model.truth().locked);
  rig.run_to(5000 * kMs);
  EXPECT_FALSE(rig.model.truth().locked);
  EXPECT_FALSE(rig.model.reading_at(5000 * kMs).locked);
  rig.model.set_forced_unlock(false);
  rig.run_to(5001 * kMs + 799 * kMs);
  EXPECT_FALSE(rig.model.truth().locked);
  rig.run_to(5001 * kMs + 800 * kMs);
  EXPECT_TRUE(rig.model.truth().locked);
}

}  // namespace
}  // namespace zenith::plant::rf
