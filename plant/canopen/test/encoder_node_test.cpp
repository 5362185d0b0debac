// CiA 406 encoder: cyclic TPDO1 on its own drifting clock, SYNC-triggered TPDO1, resolution,
// the dropout hook, no PDOs outside operational.
#include "plant/canopen/encoder_node.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "plant/canopen/test/scripted_master.hpp"

namespace zenith::plant::canopen {
namespace {

using testing::is_download_ok;
using testing::is_upload;
using testing::kMs;
using testing::ScriptedMaster;

/// Records when it was asked; reads a slow ramp so each frame carries its own instant.
struct RecordingSource final : EncoderSource {
  std::uint32_t position_counts(std::int64_t transmit_ns) noexcept override {
    calls.push_back(transmit_ns);
    return value_at(transmit_ns);
  }
  static std::uint32_t value_at(std::int64_t t_ns) {
    return static_cast<std::uint32_t>((t_ns / 1000) % 65536);
  }
  std::vector<std::int64_t> calls;
};

struct ConstantSource final : EncoderSource {
  std::uint32_t position_counts(std::int64_t) noexcept override { return counts; }
  std::uint32_t counts = 0;
};

std::uint32_t position_of(const EmittedFrame& e) {
  can::EncoderPosition p;
  EXPECT_TRUE(can::decode(e.frame, p).ok());
  return p.position_counts;
}

std::vector<EmittedFrame> tpdos(const std::vector<EmittedFrame>& frames) {
  return ScriptedMaster::filter(frames, 0x191);
}

TEST(EncoderCyclic, SendInstantsFollowTheDriftingClockExactly) {
  EncoderConfig config;
  config.clock_drift_ppm = 50.0;  // 10 ms on the encoder = 10.0005 ms on the bus
  RecordingSource source;
  EncoderNode encoder(config, source);
  ScriptedMaster master(encoder);
  master.power_on(0);
  const std::int64_t start_ns = 1'234'567;
  master.start(start_ns);
  EXPECT_TRUE(master.out.empty());  // the first TPDO waits one period
  const auto frames = tpdos(master.run_until(start_ns + 1000 * kMs + 50'000));
  ASSERT_EQ(frames.size(), 100u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::int64_t expected = start_ns + static_cast<std::int64_t>(i + 1) * 10'000'500;
    EXPECT_EQ(frames[i].due_ns, expected) << i;
    EXPECT_EQ(frames[i].frame.len, 4);
    EXPECT_EQ(position_of(frames[i]), RecordingSource::value_at(expected)) << i;
  }
  ASSERT_EQ(source.calls.size(), 100u);
  EXPECT_EQ(source.calls.back(), start_ns + 100 * 10'000'500);
}

TEST(EncoderCyclic, NegativeDriftRunsFast) {
  EncoderConfig config;
  config.clock_drift_ppm = -20.0;
  ConstantSource source;
  EncoderNode encoder(config, source);
  ScriptedMaster master(encoder);
  master.power_on(0);
  master.start(0);
  const auto frames = tpdos(master.run_until(30 * kMs));
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].due_ns, 9'999'800);
  EXPECT_EQ(frames[2].due_ns, 29'999'400);
}

TEST(EncoderCyclic, TimerRestartsOnEnteringOperational) {
  ConstantSource source;
  EncoderNode encoder(EncoderConfig{}, source);
  ScriptedMaster master(encoder);
  master.power_on(0);
  master.start(0);
  EXPECT_EQ(tpdos(master.run_until(35 * kMs)).size(), 3u);
  master.nmt(can::NmtCommand::kEnterPreOperational, 37 * kMs);
  EXPECT_EQ(encoder.next_deadline_ns(), kNever);
  master.start(52 * kMs + 500'000);
  EXPECT_EQ(encoder.next_deadline_ns(), 62 * kMs + 500'000);
  master.nmt(can::NmtCommand::kStop, 55 * kMs);
  master.start(56 * kMs);
  EXPECT_EQ(encoder.next_deadline_ns(), 66 * kMs);
}

TEST(EncoderCyclic, NoPdosOutsideOperational) {
  EncoderConfig config;
  config.heartbeat_ms = 100;
  RecordingSource source;
  EncoderNode encoder(config, source);
  ScriptedMaster master(encoder);
  master.power_on(0);
  EXPECT_TRUE(tpdos(master.run_until(500 * kMs)).empty());  // pre-operational
  master.start(500 * kMs);
  master.nmt(can::NmtCommand::kStop, 501 * kMs);
  auto frames = master.run_until(1000 * kMs);
  EXPECT_TRUE(tpdos(frames).empty());
  EXPECT_EQ(ScriptedMaster::filter(frames, 0x711).size(), 5u);  // heartbeats only
  // SYNC-triggered transmission is no different.
  master.nmt(can::NmtCommand::kEnterPreOperational, 1002 * kMs);
  ASSERT_TRUE(is_download_ok(master.write(0x1800, 2, 1, 1, 1003 * kMs)));
  for (int i = 0; i < 5; ++i) {
    master.sync((1010 + 10 * i) * kMs);
    EXPECT_TRUE(master.out.empty());
  }
  EXPECT_TRUE(source.calls.empty());
}

TEST(EncoderSync, TransmitsEveryNthSyncAtTheSyncTime) {
  RecordingSource source;
  EncoderNode encoder(EncoderConfig{}, source);
  ScriptedMaster master(encoder);
  master.power_on(0);
  ASSERT_TRUE(is_download_ok(master.write(0x1800, 2, 3, 1, 1 * kMs)));
  master.start(2 * kMs);
  EXPECT_EQ(encoder.next_deadline_ns(), kNever);  // no cyclic timer in this mode
  std::vector<std::int64_t> sent_at;
  for (int i = 1; i <= 10; ++i) {
    const std::int64_t t = i * 10 * kMs + 7;
    master.sync(t, static_cast<std::uint8_t>(i));
    for (const EmittedFrame& e : master.with_id(0x191)) {
      EXPECT_EQ(e.due_ns, t);
      EXPECT_EQ(position_of(e), RecordingSource::value_at(t));
      sent_at.push_back(t);
    }
  }
  EXPECT_EQ(sent_at, (std::vector<std::int64_t>{30 * kMs + 7, 60 * kMs + 7, 90 * kMs + 7}));
  EXPECT_EQ(source.calls, sent_at);
}

TEST(EncoderSync, TypeOneSendsOnEverySyncAndCyclicIgnoresSync) {
  ConstantSource source;
  EncoderNode encoder(EncoderConfig{}, source);
  ScriptedMaster master(encoder);
  master.power_on(0);
  master.start(0);
  master.sync(1 * kMs);
  EXPECT_TRUE(master.out.empty());  // type 254: SYNC does nothing
  ASSERT_TRUE(is_download_ok(master.write(0x1800, 2, 1, 1, 2 * kMs)));
  EXPECT_EQ(encoder.next_deadline_ns(), kNever);
  for (int i = 0; i < 4; ++i) {
    master.sync((3 + i) * kMs);
    EXPECT_EQ(master.with_id(0x191).size(), 1u);
  }
}

TEST(EncoderCyclic, CyclicTimerWritesRestartTheTimer) {
  ConstantSource source;
  EncoderNode encoder(EncoderConfig{}, source);
  ScriptedMaster master(encoder);
  master.power_on(0);
  master.start(0);
  master.run_until(20 * kMs);
  ASSERT_TRUE(is_download_ok(master.write(0x6200, 0, 25, 2, 23 * kMs)));
  EXPECT_EQ(encoder.next_deadline_ns(), 48 * kMs);
  EXPECT_TRUE(is_upload(master.read(0x1800, 5, 24 * kMs), 25, 2));  // the same timer
  ASSERT_TRUE(is_download_ok(master.write(0x1800, 5, 5, 2, 30 * kMs)));
  EXPECT_TRUE(is_upload(master.read(0x6200, 0, 31 * kMs), 5, 2));
  EXPECT_EQ(encoder.next_deadline_ns(), 35 * kMs);
  ASSERT_TRUE(is_download_ok(master.write(0x6200, 0, 0, 2, 32 * kMs)));
  EXPECT_EQ(encoder.next_deadline_ns(), kNever);
  EXPECT_TRUE(tpdos(master.run_until(100 * kMs)).empty());
}

TEST(EncoderResolution, MeasuringUnitsScaleThePhysicalCounts) {
  ConstantSource source;
  source.counts = 0x8000 + 3;  // half a turn and a bit, at 16 bits
  EncoderNode encoder(EncoderConfig{}, source);
  ScriptedMaster master(encoder);
  master.power_on(0);
  EXPECT_TRUE(is_upload(master.read(0x6004, 0, kMs), 0x8003, 4));
  ASSERT_TRUE(is_download_ok(master.write(0x6001, 0, 4096, 4, kMs)));
  EXPECT_TRUE(is_upload(master.read(0x6002, 0, kMs), 4096, 4));  // single-turn: follows
  EXPECT_TRUE(is_upload(master.read(0x6004, 0, kMs), 2048, 4));
  EXPECT_TRUE(is_upload(master.read(0x6501, 0, kMs), 65536, 4));
  ASSERT_TRUE(is_download_ok(master.write(0x6002, 0, 1000, 4, kMs)));
  EXPECT_EQ(encoder.scale(0x8003), 2048u % 1000u);
  master.start(2 * kMs);
  const auto frames = tpdos(master.run_until(12 * kMs));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(position_of(frames[0]), 48u);
}

TEST(EncoderConfigTest, RejectsImpossibleConfigurations) {
  ConstantSource source;
  EncoderConfig too_fine;
  too_fine.counts_per_rev = 1u << 17;
  EXPECT_THROW(EncoderNode(too_fine, source), std::invalid_argument);
  EncoderConfig bad_type;
  bad_type.transmission_type = 0;
  EXPECT_THROW(EncoderNode(bad_type, source), std::invalid_argument);
  EncoderConfig bad_id;
  bad_id.node_id = 0;
  EXPECT_THROW(EncoderNode(bad_id, source), std::invalid_argument);
}

TEST(EncoderDropout, SilentHookKeepsTheScheduleAndSendsNothing) {
  RecordingSource source;
  EncoderNode encoder(EncoderConfig{}, source);
  ScriptedMaster master(encoder);
  master.power_on(0);
  master.start(0);
  encoder.set_pdo_silent(true);
  EXPECT_TRUE(tpdos(master.run_until(50 * kMs)).empty());
  EXPECT_TRUE(source.calls.empty());
  encoder.set_pdo_silent(false);
  const auto frames = tpdos(master.run_until(70 * kMs));
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].due_ns, 60 * kMs);
  EXPECT_EQ(frames[1].due_ns, 70 * kMs);
}

TEST(EncoderDropout, DisabledPdoSendsNothingUntilReenabled) {
  ConstantSource source;
  EncoderNode encoder(EncoderConfig{}, source);
  ScriptedMaster master(encoder);
  master.power_on(0);
  ASSERT_TRUE(is_download_ok(master.write(0x1800, 1, 0x80000191, 4, kMs)));
  master.start(2 * kMs);
  EXPECT_TRUE(tpdos(master.run_until(50 * kMs)).empty());
  ASSERT_TRUE(is_download_ok(master.write(0x1800, 1, 0x40000191, 4, 55 * kMs)));
  const auto frames = tpdos(master.run_until(70 * kMs));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].due_ns, 65 * kMs);  // a write to 0x1800 restarts the timer
}

}  // namespace
}  // namespace zenith::plant::canopen
