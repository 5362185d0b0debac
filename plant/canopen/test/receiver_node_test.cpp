// Tracking receiver: boot-up and heartbeat, its objects by SDO, the range checks of the writable
// ones, TPDO1 on every n-th SYNC with the reading at the SYNC's instant, the exact bytes
// (negative level, saturation), the counter's wrap, and no TPDO outside operational.
#include "plant/canopen/receiver_node.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "plant/canopen/test/scripted_master.hpp"

namespace zenith::plant::canopen {
namespace {

using can::SdoAbortCode;
using testing::is_abort;
using testing::is_download_ok;
using testing::is_upload;
using testing::kMs;
using testing::ScriptedMaster;

constexpr std::uint32_t kTpdo1 = 0x1A1;

/// The seam double: returns `reading`, records when it was asked.
struct FakeSource final : ReceiverSource {
  ReceiverReading reading_at(std::int64_t transmit_ns) noexcept override {
    calls.push_back(transmit_ns);
    return reading;
  }
  ReceiverReading reading{-85.234, 45.666, true, true, false};
  std::vector<std::int64_t> calls;
};

std::vector<std::uint8_t> bytes_of(const EmittedFrame& e) {
  return {e.frame.data.begin(), e.frame.data.begin() + e.frame.len};
}

can::ReceiverLevel decoded(const EmittedFrame& e) {
  can::ReceiverLevel r;
  EXPECT_TRUE(can::decode(e.frame, r).ok());
  return r;
}

struct Bench {
  explicit Bench(const ReceiverConfig& config = {}) : node(config, source), master(node) {}
  /// Powered and operational at 1 ms.
  void start() {
    master.power_on(0);
    master.start(1 * kMs);
  }
  /// One SYNC at t_ns; the TPDOs it caused.
  std::vector<EmittedFrame> sync(std::int64_t t_ns) {
    master.sync(t_ns);
    return master.with_id(kTpdo1);
  }
  FakeSource source;
  ReceiverNode node;
  ScriptedMaster master;
};

TEST(ReceiverBoot, BootUpThenHeartbeatsInEachState) {
  ReceiverConfig config;
  config.heartbeat_ms = 100;
  Bench b(config);
  b.master.power_on(0);
  ASSERT_EQ(b.master.out.size(), 1u);
  EXPECT_EQ(b.master.out.begin()->frame, testing::make_frame(0x721, {0x00}));
  const auto pre = ScriptedMaster::filter(b.master.run_until(200 * kMs), 0x721);
  ASSERT_EQ(pre.size(), 2u);
  EXPECT_EQ(pre[0].due_ns, 100 * kMs);
  EXPECT_EQ(pre[1].frame.data[0], 0x7F);
  b.master.start(250 * kMs);
  const auto op = ScriptedMaster::filter(b.master.run_until(300 * kMs), 0x721);
  ASSERT_EQ(op.size(), 1u);
  EXPECT_EQ(op[0].frame.data[0], 0x05);
  EXPECT_EQ(b.node.nmt_state(), can::NmtState::kOperational);
}

TEST(ReceiverSdo, ReadsEveryObject) {
  Bench b;
  b.master.power_on(0);
  ScriptedMaster& m = b.master;
  EXPECT_TRUE(is_upload(m.read(0x1000, 0, kMs), 0, 4));
  EXPECT_TRUE(is_upload(m.read(0x1018, 1, kMs), kZenithVendorId, 4));
  EXPECT_TRUE(is_upload(m.read(0x1018, 2, kMs), kReceiverProductCode, 4));
  EXPECT_TRUE(is_upload(m.read(0x1014, 0, kMs), 0xA1, 4));
  EXPECT_TRUE(is_upload(m.read(0x1800, 1, kMs), 0x400001A1, 4));
  EXPECT_TRUE(is_upload(m.read(0x1800, 2, kMs), 1, 1));
  EXPECT_TRUE(is_upload(m.read(0x1A00, 0, kMs), 4, 1));
  EXPECT_TRUE(is_upload(m.read(0x1A00, 1, kMs), 0x21000010, 4));
  EXPECT_TRUE(is_upload(m.read(0x1A00, 2, kMs), 0x21010010, 4));
  EXPECT_TRUE(is_upload(m.read(0x1A00, 3, kMs), 0x21020008, 4));
  EXPECT_TRUE(is_upload(m.read(0x1A00, 4, kMs), 0x21030008, 4));
  // The measurement objects read the source at the request's instant.
  EXPECT_TRUE(is_upload(m.read(0x2100, 0, 2 * kMs), 0xDEB5, 2));  // -85.23 dBm
  EXPECT_TRUE(is_upload(m.read(0x2101, 0, 3 * kMs), 4567, 2));    // 45.67 dB-Hz
  EXPECT_TRUE(is_upload(m.read(0x2102, 0, 4 * kMs), 0x03, 1));    // locked, level valid
  EXPECT_EQ(b.source.calls, (std::vector<std::int64_t>{2 * kMs, 3 * kMs, 4 * kMs}));
  EXPECT_TRUE(is_upload(m.read(0x2103, 0, kMs), 0, 1));  // no measurement sent yet
  EXPECT_TRUE(is_upload(m.read(0x2110, 0, kMs), 100, 2));
  EXPECT_TRUE(is_upload(m.read(0x2111, 0, kMs), 3500, 2));
  EXPECT_TRUE(is_abort(m.read(0x2104, 0, kMs), SdoAbortCode::kObjectDoesNotExist));
  EXPECT_TRUE(is_abort(m.read(0x2100, 1, kMs), SdoAbortCode::kSubindexDoesNotExist));
}

TEST(ReceiverSdo, WritesAreRangeChecked) {
  ReceiverConfig config;
  config.averaging_time_ms = 250;
  config.lock_threshold_centi_dbhz = 4200;
  Bench b(config);
  b.master.power_on(0);
  ScriptedMaster& m = b.master;
  EXPECT_EQ(b.node.averaging_time_ms(), 250);
  EXPECT_DOUBLE_EQ(b.node.lock_threshold_dbhz(), 42.0);
  EXPECT_TRUE(is_abort(m.write(0x2110, 0, 0, 2, kMs), SdoAbortCode::kValueTooLow));
  EXPECT_TRUE(is_abort(m.write(0x2110, 0, 1001, 2, kMs), SdoAbortCode::kValueTooHigh));
  EXPECT_TRUE(is_abort(m.write(0x2110, 0, 20, 4, kMs), SdoAbortCode::kLengthMismatch));
  EXPECT_EQ(b.node.averaging_time_ms(), 250);
  EXPECT_TRUE(is_download_ok(m.write(0x2110, 0, 1, 2, kMs)));
  EXPECT_EQ(b.node.averaging_time_ms(), 1);
  EXPECT_TRUE(is_download_ok(m.write(0x2110, 0, 1000, 2, kMs)));
  EXPECT_EQ(b.node.averaging_time_ms(), 1000);
  EXPECT_TRUE(is_download_ok(m.write(0x2111, 0, 3825, 2, kMs)));
  EXPECT_EQ(b.node.lock_threshold_centi_dbhz(), 3825);
  EXPECT_DOUBLE_EQ(b.node.lock_threshold_dbhz(), 38.25);
  for (std::uint16_t index : std::initializer_list<std::uint16_t>{0x2100, 0x2101, 0x2102, 0x2103}) {
    EXPECT_TRUE(is_abort(m.write(index, 0, 0, 0, kMs), SdoAbortCode::kWriteOfReadOnly)) << index;
  }
  for (std::uint32_t type : {0u, 241u, 254u, 255u}) {
    EXPECT_TRUE(is_abort(m.write(0x1800, 2, type, 1, kMs), SdoAbortCode::kInvalidValue)) << type;
  }
  // Reset node brings the power-on values back; reset communication keeps them.
  m.nmt(can::NmtCommand::kResetCommunication, 2 * kMs);
  EXPECT_EQ(b.node.averaging_time_ms(), 1000);
  m.nmt(can::NmtCommand::kResetNode, 3 * kMs);
  EXPECT_EQ(b.node.averaging_time_ms(), 250);
  EXPECT_EQ(b.node.lock_threshold_centi_dbhz(), 4200);
}

TEST(ReceiverTpdo, EverySyncAtTheSyncInstant) {
  Bench b;
  b.start();
  std::vector<std::int64_t> sent_at;
  for (int i = 1; i <= 5; ++i) {
    const std::int64_t t = i * 10 * kMs + 3;
    for (const EmittedFrame& e : b.sync(t)) {
      EXPECT_EQ(e.due_ns, t);
      EXPECT_EQ(decoded(e).counter, i);
      sent_at.push_back(t);
    }
  }
  EXPECT_EQ(sent_at.size(), 5u);
  EXPECT_EQ(b.source.calls, sent_at);
}

TEST(ReceiverTpdo, EveryNthSyncCountedFromTheWrite) {
  Bench b;
  b.master.power_on(0);
  ASSERT_TRUE(is_download_ok(b.master.write(0x1800, 2, 3, 1, kMs)));
  b.master.start(2 * kMs);
  std::vector<int> sent_on;
  for (int i = 1; i <= 10; ++i) {
    if (!b.sync(i * 10 * kMs).empty()) sent_on.push_back(i);
  }
  EXPECT_EQ(sent_on, (std::vector<int>{3, 6, 9}));
  ASSERT_TRUE(is_download_ok(b.master.write(0x1800, 2, 2, 1, 105 * kMs)));
  sent_on.clear();
  for (int i = 11; i <= 15; ++i) {
    if (!b.sync(i * 10 * kMs).empty()) sent_on.push_back(i);
  }
  EXPECT_EQ(sent_on, (std::vector<int>{12, 14}));
}

TEST(ReceiverTpdo, ExactBytesOfAReading) {
  Bench b;
  b.start();
  const auto frames = b.sync(10 * kMs);
  ASSERT_EQ(frames.size(), 1u);
  // -85.234 dBm -> -8523, 45.666 dB-Hz -> 4567, locked and valid, first measurement.
  EXPECT_EQ(bytes_of(frames[0]), (std::vector<std::uint8_t>{0xB5, 0xDE, 0xD7, 0x11, 0x03, 0x01}));
  b.source.reading = {-0.005, 0.004, false, false, true};  // halves round away from zero
  EXPECT_EQ(bytes_of(b.sync(20 * kMs).at(0)),
            (std::vector<std::uint8_t>{0xFF, 0xFF, 0x00, 0x00, 0x04, 0x02}));
  EXPECT_TRUE(is_upload(b.master.read(0x2100, 0, 21 * kMs), 0xFFFF, 2));
  EXPECT_TRUE(is_upload(b.master.read(0x2103, 0, 21 * kMs), 2, 1));
  EXPECT_EQ(b.node.saturated_readings(), 0u);
}

TEST(ReceiverTpdo, OutOfRangeValuesSaturateAndAreCounted) {
  struct Case {
    double level_dbm;
    double cn0_dbhz;
    std::vector<std::uint8_t> first_four;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Case cases[] = {
      {-327.68, 655.35, {0x00, 0x80, 0xFF, 0xFF}},  // the ends themselves fit
      {-400.0, 0.0, {0x00, 0x80, 0x00, 0x00}},     {327.675, -3.0, {0xFF, 0x7F, 0x00, 0x00}},
      {0.0, 700.0, {0x00, 0x00, 0xFF, 0xFF}},      {nan, nan, {0x00, 0x80, 0x00, 0x00}},
      {-inf, inf, {0x00, 0x80, 0xFF, 0xFF}},
  };
  Bench b;
  b.start();
  std::int64_t t = 10 * kMs;
  for (const Case& c : cases) {
    b.source.reading.level_dbm = c.level_dbm;
    b.source.reading.cn0_dbhz = c.cn0_dbhz;
    const auto frames = b.sync(t += 10 * kMs);
    ASSERT_EQ(frames.size(), 1u);
    const std::vector<std::uint8_t> bytes = bytes_of(frames[0]);
    EXPECT_EQ(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + 4), c.first_four)
        << c.level_dbm << " dBm " << c.cn0_dbhz << " dB-Hz";
  }
  EXPECT_EQ(b.node.saturated_readings(), 5u);  // all but the first
  b.source.reading.level_dbm = -1000.0;
  EXPECT_TRUE(is_upload(b.master.read(0x2100, 0, t + kMs), 0x8000, 2));
  EXPECT_EQ(b.node.saturated_readings(), 6u);  // an SDO read saturates and counts too
}

TEST(ReceiverTpdo, CounterWrapsFrom255To0) {
  Bench b;
  b.start();
  std::vector<int> counters;
  for (int i = 1; i <= 258; ++i) {
    for (const EmittedFrame& e : b.sync(i * 10 * kMs)) counters.push_back(decoded(e).counter);
  }
  ASSERT_EQ(counters.size(), 258u);
  for (int i = 0; i < 258; ++i) EXPECT_EQ(counters[i], (i + 1) % 256) << i;
  // Reset communication keeps the counter, reset node restarts it.
  b.master.nmt(can::NmtCommand::kResetCommunication, 2600 * kMs);
  b.master.start(2601 * kMs);
  EXPECT_EQ(decoded(b.sync(2610 * kMs).at(0)).counter, 3);
  b.master.nmt(can::NmtCommand::kResetNode, 2620 * kMs);
  b.master.start(2621 * kMs);
  EXPECT_EQ(decoded(b.sync(2630 * kMs).at(0)).counter, 1);
}

TEST(ReceiverTpdo, NothingOutsideOperational) {
  ReceiverConfig config;
  config.heartbeat_ms = 50;
  Bench b(config);
  b.master.power_on(0);
  for (int i = 1; i <= 5; ++i) EXPECT_TRUE(b.sync(i * 10 * kMs).empty());  // pre-operational
  b.master.start(60 * kMs);
  EXPECT_EQ(b.sync(70 * kMs).size(), 1u);
  b.master.nmt(can::NmtCommand::kStop, 75 * kMs);
  for (int i = 8; i <= 12; ++i) EXPECT_TRUE(b.sync(i * 10 * kMs).empty());  // stopped
  const auto heartbeats = ScriptedMaster::filter(b.master.run_until(200 * kMs), 0x721);
  ASSERT_EQ(heartbeats.size(), 2u);  // 150 and 200 ms: the node is alive, just stopped
  EXPECT_EQ(heartbeats[1].frame.data[0], 0x04);
  b.master.nmt(can::NmtCommand::kEnterPreOperational, 201 * kMs);
  EXPECT_TRUE(b.sync(210 * kMs).empty());
  EXPECT_EQ(b.source.calls, (std::vector<std::int64_t>{70 * kMs}));
  EXPECT_TRUE(is_upload(b.master.read(0x2103, 0, 211 * kMs), 1, 1));
}

TEST(ReceiverTpdo, SilentPdoKeepsMeasuringAndADisabledOneDoesNot) {
  Bench b;
  b.start();
  EXPECT_EQ(decoded(b.sync(10 * kMs).at(0)).counter, 1);
  b.node.set_pdo_silent(true);
  EXPECT_TRUE(b.sync(20 * kMs).empty());
  EXPECT_TRUE(b.sync(30 * kMs).empty());
  b.node.set_pdo_silent(false);
  EXPECT_EQ(decoded(b.sync(40 * kMs).at(0)).counter, 4);  // the controller sees two missed
  ASSERT_TRUE(is_download_ok(b.master.write(0x1800, 1, 0x800001A1, 4, 45 * kMs)));
  EXPECT_TRUE(b.sync(50 * kMs).empty());
  EXPECT_EQ(b.source.calls.size(), 4u);
  ASSERT_TRUE(is_download_ok(b.master.write(0x1800, 1, 0x400001A1, 4, 55 * kMs)));
  EXPECT_EQ(decoded(b.sync(60 * kMs).at(0)).counter, 5);
}

TEST(ReceiverEmcy, DeviceErrorsGoOutOnItsEmcyId) {
  Bench b;
  b.start();
  b.master.out.clear();
  b.node.raise_error(0xFF00, 2 * kMs, b.master.out);
  const auto emcys = b.master.emcys();
  ASSERT_EQ(emcys.size(), 1u);
  EXPECT_EQ(emcys[0].node, 0x21);
  EXPECT_EQ(emcys[0].error_code, 0xFF00);
  EXPECT_EQ(emcys[0].error_register, 0x81);
}

TEST(ReceiverConfigTest, RejectsImpossibleConfigurations) {
  FakeSource source;
  for (std::uint16_t ms : std::initializer_list<std::uint16_t>{0, 1001}) {
    ReceiverConfig c;
    c.averaging_time_ms = ms;
    EXPECT_THROW(ReceiverNode(c, source), std::invalid_argument) << ms;
  }
  for (std::uint8_t type : std::initializer_list<std::uint8_t>{0, 241, 254}) {
    ReceiverConfig c;
    c.transmission_type = type;
    EXPECT_THROW(ReceiverNode(c, source), std::invalid_argument) << int{type};
  }
  ReceiverConfig bad_id;
  bad_id.node_id = 128;
  EXPECT_THROW(ReceiverNode(bad_id, source), std::invalid_argument);
}

}  // namespace
}  // namespace zenith::plant::canopen
