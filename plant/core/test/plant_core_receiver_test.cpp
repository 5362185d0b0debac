// The tracking receiver in the plant core: present only with an RF setup, on the bus as node
// 0x21, its TPDO on each SYNC carrying the RF model's level for the mount's true pointing.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "plant/core/plant_core.hpp"

namespace zenith::plant {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kStartNs = 1'000 * kMs;
constexpr std::uint32_t kReceiverLevelId = 0x180 + 0x21;

struct Frames final : PlantFrameOutput {
  void send(const canopen::EmittedFrame& e) noexcept override { sent.push_back(e.frame); }
  std::vector<can::CanFrame> with_id(std::uint32_t id) const {
    std::vector<can::CanFrame> out;
    for (const auto& f : sent) {
      if (f.id == id) out.push_back(f);
    }
    return out;
  }
  std::vector<can::CanFrame> sent;
};

struct SiteTruth final : TruthOutput {
  bool publish(TruthSample& t) noexcept override {
    if (!seen) az_deg = t.site_az_deg, el_deg = t.site_el_deg;
    seen = true;
    return true;
  }
  bool event(std::int64_t, std::string_view, std::string_view, std::string_view, std::string_view,
             double) noexcept override {
    return true;
  }
  bool seen = false;
  double az_deg = 0.0, el_deg = 0.0;
};

can::TimedFrame frame_at(std::int64_t t_ns, std::uint32_t id, std::vector<std::uint8_t> data) {
  can::TimedFrame f{};
  f.t_ns = t_ns;
  f.frame.id = id;
  f.frame.len = static_cast<std::uint8_t>(data.size());
  if (!data.empty()) std::memcpy(f.frame.data.data(), data.data(), data.size());
  return f;
}

/// NMT start of every node, then a SYNC every 10 ms up to end_ns, the nodes' deadlines between.
void run_with_syncs(PlantCore& core, std::int64_t end_ns) {
  core.on_frame(frame_at(kStartNs + 5 * kMs, 0x000, {0x01, 0x00}));
  for (std::int64_t t = kStartNs + 10 * kMs; t <= end_ns; t += 10 * kMs) {
    for (std::int64_t d = core.next_deadline_ns(); d < t; d = core.next_deadline_ns()) {
      core.on_deadline(d);
    }
    core.on_frame(frame_at(t, 0x080, {}));
  }
}

double level_dbm(const can::CanFrame& f) {
  const auto raw = static_cast<std::int16_t>(f.data[0] | (f.data[1] << 8));
  return 0.01 * raw;
}

/// The mount's pointing on the sky at power-on (no receiver needed for it).
SiteTruth home_pointing() {
  Frames frames;
  SiteTruth truth;
  PlantCore core(default_plant_setup(), frames, &truth);
  core.start(kStartNs);
  core.power_on();
  return truth;
}

/// A track beacon held `off_deg` below the mount's home pointing (near the zenith).
PlantSetup setup_with_beacon_off_by(double off_deg) {
  const SiteTruth home = home_pointing();
  const double el = home.el_deg - off_deg;
  return parse_plant_setup_string(
      fmt::format("beacon:\n  kind: track\n  track: [[0, {0}, {1}], [600, {0}, {1}]]\n"
                  "receiver: {{scintillation_sigma_db: 0}}\n",
                  home.az_deg, el),
      "rf.yaml");
}

TEST(PlantCoreReceiver, AbsentWithoutAnRfSetup) {
  Frames frames;
  PlantCore core(default_plant_setup(), frames, nullptr);
  core.start(kStartNs);
  core.power_on();
  EXPECT_EQ(core.receiver(), nullptr);
  EXPECT_TRUE(frames.with_id(0x700 + 0x21).empty());
}

TEST(PlantCoreReceiver, OnTheBeaconItReportsTheClearSkyLevelOnEverySync) {
  const PlantSetup setup = setup_with_beacon_off_by(0.0);
  ASSERT_TRUE(setup.rf.has_value());
  Frames frames;
  PlantCore core(setup, frames, nullptr);
  core.start(kStartNs);
  core.power_on();
  ASSERT_NE(core.receiver(), nullptr);
  EXPECT_EQ(frames.with_id(0x700 + 0x21).size(), 1u) << "boot-up";
  run_with_syncs(core, kStartNs + 4'000 * kMs);
  const auto tpdos = frames.with_id(kReceiverLevelId);
  EXPECT_EQ(tpdos.size(), 400u) << "one per SYNC";
  const can::CanFrame& last = tpdos.back();
  EXPECT_EQ(last.data[4] & 0x3, 0x3) << "locked and level valid after the reacquisition time";
  EXPECT_NEAR(level_dbm(last), setup.rf->receiver.beacon_level_dbm, 0.1);
  // The mount settles a little after power-on; its true pointing stays within 0.05 deg of the
  // beacon (a wrong site transform would put it degrees away).
  EXPECT_LT(core.receiver_model()->truth().off_axis_rad, 0.05 * M_PI / 180.0);
}

TEST(PlantCoreReceiver, HalfABeamwidthOffTheLevelIsThreeDecibelsDown) {
  // Half the half-power beamwidth off axis is the -3 dB point, by definition of the width.
  const PlantSetup on_axis = setup_with_beacon_off_by(0.0);
  Frames probe_frames;
  const PlantCore probe(on_axis, probe_frames, nullptr);
  const double half_width_deg =
      probe.receiver_model()->antenna().half_power_beamwidth_rad() * 0.5 * 180.0 / M_PI;
  const PlantSetup setup = setup_with_beacon_off_by(half_width_deg);
  Frames frames;
  PlantCore core(setup, frames, nullptr);
  core.start(kStartNs);
  core.power_on();
  run_with_syncs(core, kStartNs + 4'000 * kMs);
  const auto tpdos = frames.with_id(kReceiverLevelId);
  ASSERT_FALSE(tpdos.empty());
  const double settled_gain_db = core.receiver_model()->truth().gain_db;
  EXPECT_NEAR(settled_gain_db, -3.01, 0.3) << "the beacon half a beamwidth off the boresight";
  // The reading is the window of 100 ms ending 5 ms before the SYNC, on the beam's slope while
  // the mount still settles: within 0.15 dB of the gain now (the detector's noise is 0.01 dB).
  EXPECT_NEAR(level_dbm(tpdos.back()), setup.rf->receiver.beacon_level_dbm + settled_gain_db, 0.15);
}

/// Every truth sample's time, active fault bits and receiver truth.
struct ReceiverTruthLog final : TruthOutput {
  struct Row {
    std::int64_t t_ns;
    std::uint32_t active_faults;
    double boresight_site[3];
    zenith_plant_ReceiverTruth rx;
  };
  bool publish(TruthSample& t) noexcept override {
    rows.push_back({t.t_ns,
                    t.active_faults,
                    {t.boresight_site[0], t.boresight_site[1], t.boresight_site[2]},
                    t.receiver});
    return true;
  }
  bool event(std::int64_t, std::string_view, std::string_view, std::string_view, std::string_view,
             double) noexcept override {
    return true;
  }
  const Row& at(std::int64_t t_ns) const {
    for (const Row& r : rows) {
      if (r.t_ns >= t_ns) return r;
    }
    return rows.back();
  }
  std::vector<Row> rows;
};

constexpr std::int64_t kFaultAtNs = kStartNs + 4'000 * kMs;

/// On the beacon for 8 s (locked from about 2 s), with `fault` (a faults: item, at 4 s) if not
/// empty.
ReceiverTruthLog run_on_beacon_with(const std::string& fault, PlantSetup* used = nullptr) {
  PlantSetup setup = setup_with_beacon_off_by(0.0);
  if (!fault.empty()) {
    const PlantSetup with_fault = parse_plant_setup_string(
        "receiver: {}\nfaults:\n  - {at_s: 4, target: receiver, " + fault + "}\n", "f.yaml");
    setup.faults = with_fault.faults;
  }
  if (used != nullptr) *used = setup;
  Frames frames;
  ReceiverTruthLog log;
  PlantCore core(setup, frames, &log);
  core.start(kStartNs);
  core.power_on();
  run_with_syncs(core, kStartNs + 8'000 * kMs);
  return log;
}

TEST(PlantCoreReceiver, TheTruthCarriesTheReceiversRfTruth) {
  PlantSetup setup;
  const ReceiverTruthLog log = run_on_beacon_with("", &setup);
  const auto& row = log.rows.back();
  const auto& last = row.rx;
  EXPECT_TRUE(last.present);
  EXPECT_TRUE(last.locked);
  EXPECT_FALSE(last.interference);
  // The off-axis angle is the one between this sample's boresight and beacon (the mount, not
  // driven, sags slowly off the beacon it started on).
  double dot = 0.0;
  for (int i = 0; i < 3; ++i) dot += row.boresight_site[i] * last.beacon_site[i];
  EXPECT_NEAR(last.off_axis_deg, std::acos(std::min(dot, 1.0)) * 180.0 / M_PI, 1e-6);
  EXPECT_LT(last.off_axis_deg, 0.3);
  EXPECT_LT(last.gain_db, 0.0);
  // Scintillation is off: level and C/N0 are the clear-sky values plus the pattern's gain.
  EXPECT_NEAR(last.level_dbm, setup.rf->receiver.beacon_level_dbm + last.gain_db, 1e-9);
  EXPECT_NEAR(last.cn0_dbhz, setup.rf->receiver.cn0_dbhz + last.gain_db, 1e-9);
  EXPECT_EQ(last.fade_db, 0.0);
  const double norm = std::hypot(last.beacon_site[0], last.beacon_site[1], last.beacon_site[2]);
  EXPECT_NEAR(norm, 1.0, 1e-12);
  EXPECT_NEAR(last.beacon_el_deg, std::asin(last.beacon_site[2]) * 180.0 / M_PI, 1e-9);

  Frames frames;
  ReceiverTruthLog none;
  PlantCore core(default_plant_setup(), frames, &none);
  core.start(kStartNs);
  core.power_on();
  ASSERT_FALSE(none.rows.empty());
  EXPECT_FALSE(none.rows.back().rx.present);
  EXPECT_EQ(none.rows.back().rx.level_dbm, 0.0);
}

TEST(PlantCoreReceiver, ARainFadeRampsTheLevelDownAndSetsItsBit) {
  PlantSetup setup;
  const ReceiverTruthLog log =
      run_on_beacon_with("kind: rain_fade, depth_db: 6, ramp_s: 1", &setup);
  const double clear_dbm = setup.rf->receiver.beacon_level_dbm;
  EXPECT_EQ(log.at(kFaultAtNs - 100 * kMs).active_faults, 0u);
  const auto& before = log.at(kFaultAtNs - 100 * kMs).rx;
  EXPECT_NEAR(before.level_dbm - before.gain_db, clear_dbm, 1e-9);
  const auto& half = log.at(kFaultAtNs + 500 * kMs);
  EXPECT_EQ(half.active_faults, zenith_plant_kActiveFaultRainFade);
  EXPECT_NEAR(half.rx.fade_db, 3.0, 0.05) << "half way down its ramp";
  const auto& full = log.at(kFaultAtNs + 1'500 * kMs);
  EXPECT_NEAR(full.rx.fade_db, 6.0, 1e-9);
  EXPECT_NEAR(full.rx.level_dbm - full.rx.gain_db, clear_dbm - 6.0, 1e-9);
  // C/N0 falls by more than the fade: the rain adds its own sky noise.
  EXPECT_LT(full.rx.cn0_dbhz - full.rx.gain_db, setup.rf->receiver.cn0_dbhz - 6.0 - 0.1);
}

TEST(PlantCoreReceiver, ABlockageDropsLevelAndCn0AtOnce) {
  PlantSetup setup;
  const ReceiverTruthLog log = run_on_beacon_with("kind: blockage, depth_db: 20", &setup);
  const auto& in = log.at(kFaultAtNs + 20 * kMs);
  EXPECT_EQ(in.active_faults, zenith_plant_kActiveFaultBlockage);
  EXPECT_NEAR(in.rx.level_dbm - in.rx.gain_db, setup.rf->receiver.beacon_level_dbm - 20.0, 1e-9);
  EXPECT_NEAR(in.rx.cn0_dbhz - in.rx.gain_db, setup.rf->receiver.cn0_dbhz - 20.0, 1e-9);
  EXPECT_EQ(in.rx.fade_db, 0.0);
}

TEST(PlantCoreReceiver, AnInterfererRaisesTheNoiseAndIsFlagged) {
  PlantSetup setup;
  const ReceiverTruthLog log = run_on_beacon_with("kind: interference, level_db: 0", &setup);
  EXPECT_FALSE(log.at(kFaultAtNs - 100 * kMs).rx.interference);
  const auto& in = log.at(kFaultAtNs + 20 * kMs);
  EXPECT_EQ(in.active_faults, zenith_plant_kActiveFaultInterference);
  EXPECT_TRUE(in.rx.interference);
  EXPECT_LT(in.rx.cn0_dbhz - in.rx.gain_db, setup.rf->receiver.cn0_dbhz - 1.0);
}

TEST(PlantCoreReceiver, AForcedUnlockTakesTheLockForItsDuration) {
  const ReceiverTruthLog log = run_on_beacon_with("kind: receiver_unlock, duration_s: 0.5");
  EXPECT_TRUE(log.at(kFaultAtNs - 100 * kMs).rx.locked);
  const auto& in = log.at(kFaultAtNs + 20 * kMs);
  EXPECT_EQ(in.active_faults, zenith_plant_kActiveFaultReceiverUnlock);
  EXPECT_FALSE(in.rx.locked);
  EXPECT_TRUE(log.rows.back().rx.locked) << "reacquired after the fault's end";
}

TEST(PlantCoreReceiver, AReceiverFaultWithoutAReceiverIsRefusedAtLoad) {
  try {
    (void)parse_plant_setup_string(
        "faults:\n  - {at_s: 1, target: receiver, kind: blockage, depth_db: 10}\n", "p.yaml");
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(),
                 "p.yaml:2: faults[0].target: a blockage fault needs the receiver: give "
                 "antenna:, beacon: or receiver:");
  }
}

TEST(PlantCoreReceiver, ANodeIdClashWithTheReceiverIsRefused) {
  EXPECT_THROW((void)parse_plant_setup_string("nodes: {receiver: 0x11}\n", "n.yaml"),
               std::runtime_error);
  const PlantSetup moved = parse_plant_setup_string("nodes: {receiver: 0x30}\n", "n.yaml");
  EXPECT_EQ(moved.nodes.receiver_node, 0x30);
}

}  // namespace
}  // namespace zenith::plant
