// Ground truth over DDS from a zenith-plant process in virtual time: every sample in order
// without gaps at the truth rate, fault starts and ends as events at their times, truth that
// agrees with what the encoders send, and the same truth bit for bit from the same seed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>

#include "can_frames/frames/nmt.hpp"
#include "can_frames/sim/daemon_process.hpp"
#include "plant/truth/truth_publisher.hpp"
#include "plant_process.hpp"
#include "tools/dds/domain_lease.hpp"

using namespace zenith;
using namespace zenith::plant::test;

namespace {

struct TruthRun {
  std::vector<plant::TruthSample> truth;
  std::vector<plant::TruthEvent> events;
  std::vector<can::TimedFrame> frames;
  int exit_status = -1;
};

TruthRun run_plant(dds_domainid_t domain, const std::string& config) {
  TruthRun run;
  dds::Participant participant(domain);
  const auto qos = dds::reliable_stream_qos();
  dds::Reader<plant::TruthSample> truth(participant, zenith_plant_PlantTruth_desc,
                                        plant::kTruthTopic, qos.get());
  dds::Reader<plant::TruthEvent> events(participant, zenith_plant_PlantEvent_desc,
                                        plant::kEventTopic, qos.get());
  can::sim::DaemonProcess daemon(ZENITH_CANBUS_PATH, true);
  can::sim::SimBusControl control(daemon.socket_path());
  auto master = std::make_unique<ScriptedMaster>(daemon.socket_path());
  PlantProcess plant({"--bus", daemon.uri(), "--dds-domain", std::to_string(domain), "--quiet",
                      "--config", config, "--wait-for-truth-readers", "1"});
  control.start(2);
  master->run_until(10 * kMs);
  master->send(can::encode(can::NmtFrame{can::NmtCommand::kStart, 0}));
  master->run_until(500 * kMs);
  run.frames = master->log();
  master.reset();
  run.exit_status = plant.stop();  // flushes the truth before it exits
  while (truth.wait(std::chrono::milliseconds(500))) truth.take(run.truth, 100000);
  while (events.wait(std::chrono::milliseconds(200))) events.take(run.events, 1000);
  return run;
}

std::string write_config() {
  const std::string path =
      ::testing::TempDir() + "/plant_truth_" + std::to_string(getpid()) + ".yaml";
  std::ofstream out(path);
  out << "profile: typical\n"
         "truth: {rate_hz: 100}\n"
         "faults:\n"
         "  - {at_s: 0.2, duration_s: 0.1, target: encoder_2, kind: dropout}\n"
         "  - {at_s: 0.25, target: drive_3, kind: drive_fault, emcy_code: 0x7121}\n";
  return path;
}

// A domain of this test process's own (ctest runs tests in parallel), the same for every run.
dds_domainid_t domain_for(int) {
  static const dds::DomainLease lease;
  return lease.id();
}

}  // namespace

TEST(PlantTruth, EverySampleAtTheTruthRateWithFaultEventsAndConsistentEncoders) {
  const TruthRun run = run_plant(domain_for(0), write_config());
  EXPECT_EQ(run.exit_status, 0);
  // The plant ran on after the master left (until SIGTERM): at least 0.5 s of samples.
  ASSERT_GE(run.truth.size(), 50u);
  for (std::size_t i = 0; i < run.truth.size(); ++i) {
    ASSERT_EQ(run.truth[i].seq, i) << "a gap in the truth stream";
    ASSERT_EQ(run.truth[i].t_ns, static_cast<long long>(i) * 10 * kMs);
  }
  // Fault starts and ends at their times, in order.
  std::vector<std::string> seen;
  for (const auto& e : run.events) {
    seen.push_back(std::string(e.kind) + " " + e.target + " " + e.fault + " " +
                   std::to_string(e.t_ns / kMs));
  }
  ASSERT_GE(seen.size(), 3u);
  EXPECT_EQ(seen[0], "fault_start encoder_2 dropout 200");
  EXPECT_EQ(seen[1], "fault_start drive_3 drive_fault 250");
  EXPECT_EQ(seen[2], "fault_end encoder_2 dropout 300");
  for (std::size_t i = 0; i < run.events.size(); ++i) EXPECT_EQ(run.events[i].seq, i);
  // The encoders read the true beta (within zero offset, eccentricity, noise and a few counts).
  const double lsb = 2.0 * M_PI / 65536.0;
  int compared = 0;
  for (const auto& f : run.frames) {
    if (f.frame.id != 0x191 || f.t_ns < 20 * kMs) continue;
    const auto& t = run.truth[static_cast<std::size_t>(f.t_ns / (10 * kMs))];
    const double counts = static_cast<double>(u32_at(f.frame, 0));
    EXPECT_NEAR(counts * lsb, t.beta_rad[0], 12 * lsb) << "at " << f.t_ns;
    ++compared;
  }
  EXPECT_GE(compared, 40);
  EXPECT_NEAR(run.truth.back().boresight_el_deg, 90.0, 0.2) << "the mount rests near home";
}

TEST(PlantTruth, SameSeedSameTruthBitForBit) {
  const std::string config = write_config();
  const TruthRun a = run_plant(domain_for(1), config);
  const TruthRun b = run_plant(domain_for(1), config);
  const std::size_t n = std::min(a.truth.size(), b.truth.size());
  ASSERT_GE(n, 50u);
  for (std::size_t i = 0; i < n; ++i) {
    // Everything up to events_published (which depends on when SIGTERM arrived) must match.
    ASSERT_EQ(std::memcmp(&a.truth[i], &b.truth[i], offsetof(plant::TruthSample, events_published)),
              0)
        << "sample " << i;
  }
}
