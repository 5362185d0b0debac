// Ground truth over DDS from a zenith-plant process in virtual time: every sample in order
// without gaps at the truth rate, fault starts and ends as events at their times, truth that
// agrees with what the encoders send, the boresight on the sky through the true (drawn) site, and
// the same truth bit for bit from the same seed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <utility>

#include "can_frames/frames/nmt.hpp"
#include "can_frames/sim/daemon_process.hpp"
#include "plant/physics/site_draw.hpp"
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
  auto truth = dds::contract::make_typed_reader(participant, dds::contract::kPlantTruth);
  auto events = dds::contract::make_typed_reader(participant, dds::contract::kPlantEvent);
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

// A configuration in the test's temporary folder, removed when it goes out of scope.
struct ConfigFile {
  std::string path;
  explicit ConfigFile(std::string p) : path(std::move(p)) {}
  ConfigFile(const ConfigFile&) = delete;
  ConfigFile& operator=(const ConfigFile&) = delete;
  ~ConfigFile() { std::remove(path.c_str()); }
};

ConfigFile write_config() {
  const std::string path =
      ::testing::TempDir() + "/plant_truth_" + std::to_string(getpid()) + ".yaml";
  std::ofstream out(path);
  out << "profile: typical\n"
         "truth: {rate_hz: 100}\n"
         "faults:\n"
         "  - {at_s: 0.2, duration_s: 0.1, target: encoder_2, kind: dropout}\n"
         "  - {at_s: 0.25, target: drive_3, kind: drive_fault, emcy_code: 0x7121}\n";
  return ConfigFile(path);
}

constexpr std::uint64_t kSiteSeed = 9;

ConfigFile write_site_config() {
  const std::string path =
      ::testing::TempDir() + "/plant_truth_site_" + std::to_string(getpid()) + ".yaml";
  std::ofstream out(path);
  out << "profile: typical\n"
         "physics: {seed: "
      << kSiteSeed
      << "}\n"
         "site: {heading_deg: 90, tilt_about_x_deg: -0.2, tilt_about_y_deg: 0.5,\n"
         "       latitude_deg: 48.1, longitude_deg: 11.6, height_m: 520}\n";
  return ConfigFile(path);
}

// site_from_mount written out here from the documented convention (docs/plant-model.md), apart
// from plant/kinematics/site_frame.cpp: R_heading * R_y(tilt_y) * R_x(tilt_x).
std::array<std::array<double, 3>, 3> expected_site_from_mount(double h_deg, double tx_deg,
                                                              double ty_deg) {
  const double h = h_deg * M_PI / 180, tx = tx_deg * M_PI / 180, ty = ty_deg * M_PI / 180;
  const double heading[3][3] = {
      {std::sin(h), -std::cos(h), 0}, {std::cos(h), std::sin(h), 0}, {0, 0, 1}};
  const double rx[3][3] = {
      {1, 0, 0}, {0, std::cos(tx), -std::sin(tx)}, {0, std::sin(tx), std::cos(tx)}};
  const double ry[3][3] = {
      {std::cos(ty), 0, std::sin(ty)}, {0, 1, 0}, {-std::sin(ty), 0, std::cos(ty)}};
  double level[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) level[i][j] += ry[i][k] * rx[k][j];
  std::array<std::array<double, 3>, 3> r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += heading[i][k] * level[k][j];
  return r;
}

// A domain of this test process's own (ctest runs tests in parallel), the same for every run.
dds_domainid_t domain_for(int) {
  static const dds::DomainLease lease;
  return lease.id();
}

}  // namespace

TEST(PlantTruth, EverySampleAtTheTruthRateWithFaultEventsAndConsistentEncoders) {
  const TruthRun run = run_plant(domain_for(0), write_config().path);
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

// A plant whose bench dies while the plant waits for its truth readers gets SIGTERM: it must
// end then, not wait out the 20 s first (the bench's death left it running past its parent).
TEST(PlantTruth, AStopWhileWaitingForReadersEndsTheWaitAtOnce) {
  const dds_domainid_t domain = domain_for(3);
  dds::Participant participant(domain);
  can::sim::DaemonProcess daemon(ZENITH_CANBUS_PATH, true);
  const ConfigFile config = write_config();
  PlantProcess plant({"--bus", daemon.uri(), "--dds-domain", std::to_string(domain), "--config",
                      config.path, "--wait-for-truth-readers", "1"});
  ASSERT_TRUE(dds::wait_for_writer_on(participant, plant::kTruthTopic, std::chrono::seconds(15)))
      << "the plant's truth writer never appeared (no reader matches it)";
  // stop() allows 10 s before SIGKILL (status -1); the wait for readers took 20 s.
  EXPECT_EQ(plant.stop(), 0) << "a stop request, not a failed wait for readers (status 1)";
}

TEST(PlantTruth, BoresightOnTheSkyThroughTheTrueSite) {
  const TruthRun run = run_plant(domain_for(2), write_site_config().path);
  EXPECT_EQ(run.exit_status, 0);
  ASSERT_GE(run.truth.size(), 50u);
  // The true site: the given values plus the draw of the typical profile with this seed.
  plant::PlantParams params = plant::profile("typical");
  params.physics.seed = kSiteSeed;
  const plant::SiteDraw draw = plant::draw_site(params);
  ASSERT_NE(draw.heading_error_deg, 0.0);
  const auto r =
      expected_site_from_mount(90.0 + draw.heading_error_deg, -0.2 + draw.tilt_about_x_error_deg,
                               0.5 + draw.tilt_about_y_error_deg);
  // And the given values alone would be visibly off (the draw is in the truth).
  const auto given = expected_site_from_mount(90.0, -0.2, 0.5);
  double worst_given_deg = 0.0;
  for (const auto& t : run.truth) {
    double site[3] = {}, from_given[3] = {};
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) {
        site[i] += r[i][k] * t.boresight_base[k];
        from_given[i] += given[i][k] * t.boresight_base[k];
      }
    }
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(t.boresight_site[i], site[i], 1e-12) << t.seq;
    const double horizontal = std::hypot(site[0], site[1]);
    double az = std::atan2(site[0], site[1]) * 180 / M_PI;  // clockwise from north
    if (az < 0) az += 360;
    ASSERT_NEAR(t.site_az_deg, az, 1e-9) << t.seq;
    ASSERT_GE(t.site_az_deg, 0.0);
    ASSERT_LT(t.site_az_deg, 360.0);
    ASSERT_NEAR(t.site_el_deg, std::atan2(site[2], horizontal) * 180 / M_PI, 1e-9) << t.seq;
    double dot = 0;
    for (int i = 0; i < 3; ++i) dot += site[i] * from_given[i];
    worst_given_deg = std::max(worst_given_deg, std::acos(std::min(1.0, dot)) * 180 / M_PI);
  }
  EXPECT_GT(worst_given_deg, 1e-4);
  // The mount rests near its own zenith, which the tilts lean 0.5 degrees east (tilt about y,
  // towards mount +x = east at heading 90) and 0.2 north (tilt about x negative, towards mount
  // +y = north): about 0.54 degrees from the site zenith.
  const auto& last = run.truth.back();
  EXPECT_NEAR(last.site_el_deg, 90.0 - std::hypot(0.5, 0.2), 0.2);
}

TEST(PlantTruth, SameSeedSameTruthBitForBit) {
  const ConfigFile config = write_config();
  const TruthRun a = run_plant(domain_for(1), config.path);
  const TruthRun b = run_plant(domain_for(1), config.path);
  const std::size_t n = std::min(a.truth.size(), b.truth.size());
  ASSERT_GE(n, 50u);
  for (std::size_t i = 0; i < n; ++i) {
    // Everything up to events_published (which depends on when SIGTERM arrived) must match.
    ASSERT_EQ(std::memcmp(&a.truth[i], &b.truth[i], offsetof(plant::TruthSample, events_published)),
              0)
        << "sample " << i;
    // ... and the site fields after it.
    ASSERT_EQ(std::memcmp(&a.truth[i].boresight_site, &b.truth[i].boresight_site,
                          sizeof(a.truth[i].boresight_site)),
              0)
        << "sample " << i;
    ASSERT_EQ(a.truth[i].site_az_deg, b.truth[i].site_az_deg) << "sample " << i;
    ASSERT_EQ(a.truth[i].site_el_deg, b.truth[i].site_el_deg) << "sample " << i;
  }
}
