// zenith-acu as a process on the built-in bus in virtual time, with another node on the bus: a
// flood of identifiers above the SYNC and below the drives' RPDOs, and a second master sending
// on a drive's RPDO COB-ID.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "acu_bench.hpp"
#include "can_frames/frames/canopen_ids.hpp"
#include "can_frames/frames/pdo.hpp"
#include "can_frames/frames/scaling.hpp"
#include "controller/config/acu_config.hpp"

using namespace zenith;
using namespace zenith::acu_test;

namespace {

constexpr std::uint8_t kOperationEnabled = 5;          // canopen::DriveState::kOperationEnabled
constexpr std::uint32_t kFaultForeignRpdo = 1u << 10;  // AcuStatus.faults bit 10
constexpr std::int64_t kNoSync = std::numeric_limits<std::int64_t>::max();

/// For each ACU cycle in [from, to): its SYNC's end of transmission on the bus (the test's
/// recorder) after the cycle's deadline (telemetry t_ns: in virtual time the loop wakes on its
/// deadline); kNoSync when no SYNC came before the next cycle.
std::vector<std::int64_t> sync_delays(AcuBench& bench, std::int64_t from, std::int64_t to) {
  std::vector<std::int64_t> syncs;
  for (const auto& f : bench.frames()) {
    if (f.frame.id == can::kIdSync) syncs.push_back(f.t_ns);
  }
  std::vector<std::int64_t> delays;
  for (const auto& t : bench.telemetry()) {
    if (t.t_ns < from || t.t_ns >= to) continue;
    const auto it = std::lower_bound(syncs.begin(), syncs.end(), t.t_ns);
    delays.push_back(it != syncs.end() && *it < t.t_ns + 10 * kMs ? *it - t.t_ns : kNoSync);
  }
  return delays;
}

std::int64_t max_of(const std::vector<std::int64_t>& v) {
  return v.empty() ? kNoSync : *std::max_element(v.begin(), v.end());
}

}  // namespace

// Another node floods identifier 0x100 (above the SYNC, below every RPDO) and saturates the bus:
// its queue never empties, so no frame with a higher identifier wins arbitration. As a FIFO
// (--tx-window 0) the ACU's SYNCs wait behind its drive RPDOs, which never win: no SYNC at all.
// In priority order, the RPDOs in the controller withdrawn whenever a SYNC must pass, each SYNC
// goes out on its deadline. Without the withdrawal (--no-tx-abort, as on SocketCAN) the one RPDO
// in the controller holds the SYNC: the bound that the window alone gives. (The plant's frames
// starve too: the ACU faults, as it should.)
struct FloodCase {
  const char* name;
  std::vector<std::string> acu_args;
  bool sync_on_time;  ///< else: the SYNCs are late, and the ACU counts them
};

class AcuFlood : public ::testing::TestWithParam<FloodCase> {};

TEST_P(AcuFlood, SyncOnTimeEveryCycleWhileAnotherNodeFloodsBelowTheRpdos) {
  BenchOptions options;
  options.acu_args = GetParam().acu_args;
  AcuBench bench(options);
  bench.run_until(1005 * kMs);
  ASSERT_EQ(bench.latest().state, zenith_acu_kStateHolding);
  // 1.3 × the bus's capacity: the flooding node's queue never empties.
  bench.flood_until(2505 * kMs, 0x100, 1.3);
  // The premise: nothing of the ACU's below the flood's priority got through.
  int rpdos = 0;
  for (const auto& f : bench.frames()) {
    rpdos += (f.t_ns > 1200 * kMs && f.t_ns < 2500 * kMs && (f.frame.id & 0x780) == 0x200);
  }
  EXPECT_EQ(rpdos, 0) << "the flood let RPDOs through: it does not saturate the bus";
  const std::vector<std::int64_t> delays = sync_delays(bench, 1100 * kMs, 2500 * kMs);
  ASSERT_GT(delays.size(), 130u);
  const std::int64_t worst = max_of(delays);
  const auto& last = bench.latest();
  if (worst == kNoSync) {
    std::printf("%s: a SYNC missing from its cycle; %llu late SYNCs\n", GetParam().name,
                static_cast<unsigned long long>(last.sync_late));
  } else {
    std::printf("%s: worst SYNC %.3f ms after its deadline; %llu late SYNCs\n", GetParam().name,
                static_cast<double>(worst) * 1e-6, static_cast<unsigned long long>(last.sync_late));
  }
  if (!GetParam().sync_on_time) {
    // SYNCs far behind, and the ACU knows it.
    EXPECT_GT(worst, 5 * kMs);
    EXPECT_GT(last.sync_late, 100u);
    return;
  }
  EXPECT_LE(worst, 1 * kMs) << "a SYNC more than 1 ms late (TIM-1)";
  EXPECT_EQ(last.sync_late, 0u);
  EXPECT_GT(last.tx_aborted, 100u) << "the RPDOs were withdrawn for the SYNCs";
}

INSTANTIATE_TEST_SUITE_P(Tx, AcuFlood,
                         ::testing::Values(FloodCase{"PriorityQueue", {}, true},
                                           FloodCase{"Fifo", {"--tx-window", "0"}, false},
                                           FloodCase{"WithoutAbort", {"--no-tx-abort"}, false}),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

namespace {

constexpr std::uint8_t kReactionDisable = 3;  // ctl::Reaction::kDisable
constexpr std::uint8_t kNmtStopped = 4;

bool operation_enabled(std::uint16_t statusword) { return (statusword & 0x6F) == 0x27; }

const plant::TruthSample* truth_at_or_after(const std::vector<plant::TruthSample>& truth,
                                            std::int64_t t) {
  for (const auto& s : truth) {
    if (s.t_ns >= t) return &s;
  }
  return nullptr;
}

/// A second master on drive 1's RPDO1 (0x201), every millisecond from `from` to `to`: the
/// CiA 402 enable sequence (shutdown, switch on, enable operation) with a target 30° away, as
/// one that wants the joint to move would send it.
void second_master(AcuBench& bench, std::int64_t from, std::int64_t to, std::int32_t target_pu) {
  for (std::int64_t t = from; t < to; t += kMs) {
    bench.run_until(t);
    for (const std::uint16_t cw : {std::uint16_t{0x06}, std::uint16_t{0x07}, std::uint16_t{0x0F}}) {
      bench.send(can::encode(can::DriveCommand{1, cw, target_pu}));
    }
  }
}

}  // namespace

// Frames on a drive's RPDO COB-ID that the ACU did not send: a second master. The ACU latches
// foreign_rpdo naming the COB-ID, disables the drives at once and stops their nodes (NMT), so
// that they listen to nobody's PDOs; it refuses a fault reset while the other master is heard,
// and recovers by a fault reset once it has been quiet for a second.
TEST(AcuSecondMaster, ForeignRpdosLatchAFaultAndTheDrivesStop) {
  BenchOptions options;
  options.capture_acu_stderr = true;
  AcuBench bench(options);
  bench.run_until(1005 * kMs);
  ASSERT_EQ(bench.latest().state, zenith_acu_kStateHolding);
  const auto* before = truth_at_or_after(bench.truth(), 1000 * kMs);
  ASSERT_NE(before, nullptr);
  const double alpha0_rad = before->alpha_rad[0];
  const auto drive = ctl::default_acu_config().canopen.can.drive;
  const std::int32_t far_pu = can::drive_rad_to_pu(drive, alpha0_rad + 30.0 * M_PI / 180.0);

  const std::int64_t attack_ns = 1103 * kMs, attack_end_ns = 1600 * kMs;
  second_master(bench, attack_ns, 1300 * kMs, far_pu);
  // While it goes on, a fault reset is refused.
  const auto reset = bench.command(zenith_acu_kCommandFaultReset, 1305 * kMs);
  ASSERT_EQ(reset.result, zenith_acu_kAckAccepted) << reset.reason;
  second_master(bench, 1300 * kMs, attack_end_ns, far_pu);
  const auto refused = bench.wait_ack(reset.command_seq, true);
  EXPECT_EQ(refused.result, zenith_acu_kAckRefused);
  EXPECT_NE(std::string(refused.reason).find("RPDO"), std::string::npos) << refused.reason;
  bench.run_until(2 * kS);
  // On stderr as it latched, while the ACU runs on (its log thread, not its final summary).
  const auto log_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  std::string log = bench.acu_stderr();
  while (log.find("foreign_rpdo") == std::string::npos &&
         std::chrono::steady_clock::now() < log_deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    log = bench.acu_stderr();
  }
  EXPECT_NE(log.find("zenith-acu: fault at 1.110000000 s (cycle 110): foreign_rpdo (COB-ID 0x201, "
                     "another node on a drive's RPDO), reaction disable"),
            std::string::npos)
      << log;
  EXPECT_FALSE(bench.acu().exited());

  // Latched in the cycle after the first frame, named, with the disable reaction.
  const zenith_acu_AcuTelemetry* detected = nullptr;
  for (const auto& t : bench.telemetry()) {
    if (t.t_ns >= attack_ns && (t.faults & kFaultForeignRpdo) != 0) {
      detected = &t;
      break;
    }
  }
  ASSERT_NE(detected, nullptr) << "the second master went unnoticed";
  EXPECT_LE(detected->t_ns - attack_ns, 10 * kMs);
  EXPECT_EQ(detected->state, zenith_acu_kStateFault);
  EXPECT_EQ(detected->reaction, kReactionDisable);
  EXPECT_EQ(detected->foreign_rpdo_cob_id, 0x201u);
  EXPECT_GT(bench.latest().foreign_rpdo_frames, 1000u);
  const auto statuses = bench.statuses();
  ASSERT_FALSE(statuses.empty());
  EXPECT_NE(std::string(statuses.back().detail).find("0x201"), std::string::npos)
      << statuses.back().detail;
  EXPECT_EQ(statuses.back().foreign_rpdo_cob_id, 0x201u);

  // The drives stop and stay stopped while the other master goes on: none follows targets,
  // their nodes are stopped, joint 1 stays where it was.
  const std::int64_t settled_ns = detected->t_ns + 50 * kMs;
  int samples = 0;
  double moved_deg = 0;
  for (const auto& s : bench.truth()) {
    if (s.t_ns < settled_ns || s.t_ns > 2 * kS) continue;
    ++samples;
    for (int leg = 0; leg < 3; ++leg) {
      EXPECT_FALSE(operation_enabled(s.drives[leg].statusword))
          << "leg " << leg + 1 << " enabled at " << s.t_ns;
      EXPECT_EQ(s.drives[leg].nmt_state, kNmtStopped) << "leg " << leg + 1 << " at " << s.t_ns;
    }
    moved_deg = std::max(moved_deg, std::abs(s.alpha_rad[0] - alpha0_rad) * 180.0 / M_PI);
  }
  ASSERT_GT(samples, 50);
  EXPECT_LT(moved_deg, 0.5) << "joint 1 followed the other master";
  std::printf(
      "second master: latched %.0f ms after its first frame; joint 1 moved %.4f deg; "
      "status \"%s\"\n",
      static_cast<double>(detected->t_ns - attack_ns) * 1e-6, moved_deg, statuses.back().detail);

  // Quiet for a second: a fault reset starts the drives' nodes, enables and holds again.
  const auto again = bench.command(zenith_acu_kCommandFaultReset, 2705 * kMs);
  ASSERT_EQ(again.result, zenith_acu_kAckAccepted) << again.reason;
  bench.run_until(4705 * kMs);
  EXPECT_EQ(bench.wait_ack(again.command_seq, true).result, zenith_acu_kAckApplied);
  const auto& last = bench.latest();
  EXPECT_EQ(last.state, zenith_acu_kStateHolding);
  EXPECT_EQ(last.faults, 0u);
  for (int leg = 0; leg < 3; ++leg) EXPECT_EQ(last.drive_state[leg], kOperationEnabled);
}
