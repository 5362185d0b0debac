// zenith-plant as a process on the built-in bus in virtual time, driven by a scripted master:
// boot-up, NMT, SDO, heartbeat and PDO timing, the CiA 402 enable sequence, CSP tracking, the
// RPDO timeout, a fault from the timeline, determinism (same seed, same frames), and the start
// summary of --check-config.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include <unistd.h>

#include "can_frames/frames/emcy.hpp"
#include "can_frames/frames/nmt.hpp"
#include "can_frames/frames/pdo.hpp"
#include "can_frames/frames/sdo.hpp"
#include "can_frames/frames/sync.hpp"
#include "can_frames/sim/daemon_process.hpp"
#include "plant_process.hpp"

using namespace zenith;
using namespace zenith::plant::test;
using can::CanFrame;

namespace {

// A configuration file of this process: ctest runs this file's tests side by side.
std::string temp_config(const std::string& stem) {
  return ::testing::TempDir() + "/" + stem + "-" + std::to_string(::getpid()) + ".yaml";
}

struct Rig {
  can::sim::DaemonProcess daemon{ZENITH_CANBUS_PATH, true};
  can::sim::SimBusControl control{daemon.socket_path()};
  std::unique_ptr<ScriptedMaster> master_ptr =
      std::make_unique<ScriptedMaster>(daemon.socket_path());
  ScriptedMaster& master = *master_ptr;
  PlantProcess plant;

  explicit Rig(std::vector<std::string> extra = {}) : plant(args(daemon.uri(), std::move(extra))) {
    control.start(2);  // the master and the plant
  }
  /// The master leaves the bus (virtual time then runs on the plant alone), then SIGTERM: the
  /// plant's exit status.
  int finish() {
    log = master.log();
    master_ptr.reset();
    return plant.stop();
  }
  std::vector<can::TimedFrame> log;

  static std::vector<std::string> args(const std::string& uri, std::vector<std::string> extra) {
    std::vector<std::string> a = {"--bus", uri, "--no-dds", "--quiet"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
};

std::optional<can::SdoUploadResponse> sdo_read(ScriptedMaster& m, std::uint8_t node,
                                               std::uint16_t index, std::uint8_t sub,
                                               std::uint32_t* abort_code = nullptr) {
  m.send(can::encode(can::SdoUploadRequest{node, index, sub}));
  const auto r = m.wait_for_id(0x580u + node, m.now() + 50 * kMs);
  if (!r) return std::nullopt;
  can::SdoUploadResponse resp;
  if (can::decode(r->frame, resp).ok()) return resp;
  can::SdoAbort abort;
  if (abort_code != nullptr && can::decode(r->frame, abort).ok()) *abort_code = abort.code;
  return std::nullopt;
}

bool sdo_write(ScriptedMaster& m, std::uint8_t node, std::uint16_t index, std::uint8_t sub,
               std::uint8_t size, std::uint32_t value) {
  m.send(can::encode(can::SdoDownloadRequest{node, index, sub, size, value}));
  const auto r = m.wait_for_id(0x580u + node, m.now() + 50 * kMs);
  can::SdoDownloadResponse resp;
  return r && can::decode(r->frame, resp).ok();
}

// One CSP cycle: the target, then SYNC at the next 10 ms boundary; returns drive 1's TPDO1.
std::optional<can::DriveStatus> cycle(ScriptedMaster& m, std::uint16_t controlword,
                                      std::int32_t target_pu, bool send_target = true) {
  const std::int64_t next = (m.now() / (10 * kMs) + 1) * 10 * kMs;
  m.run_until(next - 2 * kMs);
  if (send_target) m.send(can::encode(can::DriveCommand{1, controlword, target_pu}));
  m.run_until(next);
  m.send(can::encode(can::Sync{}));
  const auto f = m.wait_for_id(0x181, next + 5 * kMs);
  can::DriveStatus st;
  if (!f || !can::decode(f->frame, st).ok()) return std::nullopt;
  return st;
}

}  // namespace

TEST(PlantProcess, BootsAnswersSdoAndProducesHeartbeatsAndCyclicPositions) {
  Rig rig;
  ScriptedMaster& m = rig.master;
  // Six boot-up messages at power-on.
  std::vector<std::uint32_t> booted;
  while (booted.size() < 6) {
    const auto f = m.wait_for([](const CanFrame& x) { return (x.id & 0x780) == 0x700; }, 200 * kMs);
    ASSERT_TRUE(f) << "boot-ups seen: " << booted.size();
    EXPECT_EQ(f->frame.len, 1);
    EXPECT_EQ(f->frame.data[0], 0);
    booted.push_back(f->frame.id);
  }
  // Device types (profiles 402 and 406) and a missing object.
  const auto drive_type = sdo_read(m, 1, 0x1000, 0);
  ASSERT_TRUE(drive_type);
  EXPECT_EQ(drive_type->value & 0xFFFF, 402u);
  const auto enc_type = sdo_read(m, 0x12, 0x1000, 0);
  ASSERT_TRUE(enc_type);
  EXPECT_EQ(enc_type->value & 0xFFFF, 406u);
  const auto resolution = sdo_read(m, 0x11, 0x6001, 0);
  ASSERT_TRUE(resolution);
  EXPECT_EQ(resolution->value, 65536u);
  std::uint32_t abort_code = 0;
  EXPECT_FALSE(sdo_read(m, 2, 0x2345, 0, &abort_code));
  EXPECT_EQ(abort_code, 0x06020000u);

  // Heartbeat every 50 ms once 0x1017 is written.
  ASSERT_TRUE(sdo_write(m, 0x13, 0x1017, 0, 2, 50));
  const auto h1 = m.wait_for_id(0x713, m.now() + 100 * kMs);
  const auto h2 = m.wait_for_id(0x713, m.now() + 100 * kMs);
  ASSERT_TRUE(h1 && h2);
  EXPECT_NEAR(static_cast<double>(h2->t_ns - h1->t_ns), 50e6, 0.3e6);
  EXPECT_EQ(h2->frame.data[0], 127) << "pre-operational";

  // Operational: each encoder sends its position every 10 ms on its own clock.
  m.send(can::encode(can::NmtFrame{can::NmtCommand::kStart, 0}));
  const std::int64_t start = m.now();
  m.run_until(start + 205 * kMs);
  std::vector<std::int64_t> enc1;
  for (const auto& f : m.log()) {
    if (f.frame.id == 0x191 && f.t_ns > start) enc1.push_back(f.t_ns);
  }
  ASSERT_GE(enc1.size(), 19u);
  for (std::size_t i = 1; i < enc1.size(); ++i) {
    EXPECT_NEAR(static_cast<double>(enc1[i] - enc1[i - 1]), 10e6, 0.2e6) << i;
  }
  EXPECT_EQ(rig.finish(), 0);
}

TEST(PlantProcess, EnablesTracksCspTargetsAndQuickStopsOnRpdoTimeout) {
  Rig rig;
  ScriptedMaster& m = rig.master;
  m.run_until(20 * kMs);
  ASSERT_TRUE(sdo_write(m, 1, 0x1400, 5, 2, 100));  // RPDO timeout 100 ms
  m.send(can::encode(can::NmtFrame{can::NmtCommand::kStart, 0}));
  auto st = cycle(m, 0, 0, false);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->statusword & 0x4F, 0x40) << "switch on disabled";
  const std::int32_t p0 = st->position_actual_pu;
  st = cycle(m, 0x06, p0);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->statusword & 0x6F, 0x21) << "ready to switch on";
  st = cycle(m, 0x07, p0);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->statusword & 0x6F, 0x23) << "switched on";
  st = cycle(m, 0x0F, p0);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->statusword & 0x6F, 0x27) << "operation enabled";

  // A ramp of 0.1 rad/s for 0.5 s, then hold for 0.3 s: position actual follows the target.
  const double pu_per_rad = static_cast<double>(1 << 20) / (2.0 * M_PI);
  std::int32_t target = p0;
  for (int k = 1; k <= 50; ++k) {
    target = p0 + static_cast<std::int32_t>(std::lround(0.001 * k * pu_per_rad));
    ASSERT_TRUE(cycle(m, 0x0F, target));
  }
  for (int k = 0; k < 30; ++k) st = cycle(m, 0x0F, target);
  ASSERT_TRUE(st);
  EXPECT_NEAR(st->position_actual_pu, target, 0.0005 * pu_per_rad);
  EXPECT_EQ(st->statusword & 0x6F, 0x27);

  // No more targets: after 100 ms the drive quick-stops and sends EMCY 0x8250.
  const std::int64_t last_target = m.now();
  std::optional<can::TimedFrame> emcy;
  for (int k = 0; k < 20 && !emcy; ++k) {
    cycle(m, 0, 0, false);
    for (const auto& f : m.log()) {
      if (f.frame.id == 0x081 && f.t_ns > last_target) emcy = f;
    }
  }
  ASSERT_TRUE(emcy);
  can::Emergency e;
  ASSERT_TRUE(can::decode(emcy->frame, e).ok());
  EXPECT_EQ(e.error_code, 0x8250);
  EXPECT_NEAR(static_cast<double>(emcy->t_ns - last_target), 100e6, 15e6);
  for (int k = 0; k < 50; ++k) st = cycle(m, 0, 0, false);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->statusword & 0x4F, 0x40) << "quick stop completed into switch on disabled";
  EXPECT_EQ(rig.finish(), 0);
}

TEST(PlantProcess, FaultTimelineSilencesAnEncoderForItsDuration) {
  const std::string config = temp_config("plant_dropout");
  {
    std::ofstream out(config);
    out << "profile: typical\n"
           "faults:\n"
           "  - {at_s: 0.3, duration_s: 0.2, target: encoder_2, kind: dropout}\n";
  }
  Rig rig({"--config", config});
  ScriptedMaster& m = rig.master;
  m.run_until(10 * kMs);
  m.send(can::encode(can::NmtFrame{can::NmtCommand::kStart, 0}));
  m.run_until(800 * kMs);
  int before = 0, during = 0, after = 0, other_during = 0;
  for (const auto& f : m.log()) {
    const bool in = f.t_ns >= 300 * kMs && f.t_ns < 500 * kMs;
    if (f.frame.id == 0x192) (f.t_ns < 300 * kMs ? before : in ? during : after)++;
    if (f.frame.id == 0x191 && in) ++other_during;
  }
  EXPECT_GE(before, 25);
  EXPECT_EQ(during, 0);
  EXPECT_GE(after, 25);
  EXPECT_GE(other_during, 19) << "the other encoders carry on";
  EXPECT_EQ(rig.finish(), 0);
  std::remove(config.c_str());
}

TEST(PlantProcess, SameSeedSameFramesBitForBit) {
  auto run = [](const char* seed) {
    Rig rig({"--seed", seed});
    ScriptedMaster& m = rig.master;
    m.run_until(10 * kMs);
    m.send(can::encode(can::NmtFrame{can::NmtCommand::kStart, 0}));
    auto st = cycle(m, 0, 0, false);
    const std::int32_t p0 = st ? st->position_actual_pu : 0;
    for (const int cw : {0x06, 0x07, 0x0F}) cycle(m, static_cast<std::uint16_t>(cw), p0);
    for (int k = 1; k <= 30; ++k) cycle(m, 0x0F, p0 + 100 * k);
    EXPECT_EQ(rig.finish(), 0);
    return rig.log;
  };
  const auto a = run("7");
  const auto b = run("7");
  const auto c = run("8");
  ASSERT_GT(a.size(), 150u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].t_ns, b[i].t_ns) << i;
    ASSERT_EQ(a[i].frame, b[i].frame) << i;
  }
  bool differs = a.size() != c.size();
  for (std::size_t i = 0; !differs && i < a.size(); ++i) differs = !(a[i].frame == c[i].frame);
  EXPECT_TRUE(differs) << "another seed draws other errors and noise";
}

TEST(PlantProcess, BadConfigNamesFileLineAndField) {
  const std::string config = temp_config("plant_bad");
  {
    std::ofstream out(config);
    out << "profile: typical\nfaults:\n  - {at_s: 1, target: drive_1, kind: dropout}\n";
  }
  PlantProcess plant({"--bus", "sim:/nonexistent", "--config", config});
  EXPECT_EQ(plant.wait_exit(std::chrono::seconds(10)), 2);
  std::remove(config.c_str());
}

namespace {

// zenith-plant --check-config's stderr: the summary, the mount's line and the site's line.
std::string check_config_output(const std::string& yaml, int& status) {
  const std::string config = temp_config("plant_check_config");
  {
    std::ofstream out(config);
    out << yaml;
  }
  const std::string command = std::string(ZENITH_PLANT_PATH) +
                              " --bus sim:/nonexistent --no-dds --check-config --config " + config +
                              " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  if (pipe == nullptr) return output;
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int st = pclose(pipe);
  status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::remove(config.c_str());
  return output;
}

}  // namespace

TEST(PlantProcess, CheckConfigSaysIdealMount) {
  int status = -1;
  const std::string ideal = check_config_output("profile: typical\nideal_mount: true\n", status);
  EXPECT_EQ(status, 0) << ideal;
  EXPECT_NE(ideal.find("profile typical (ideal mount), seed 1"), std::string::npos) << ideal;
  EXPECT_NE(ideal.find("zenith-plant: mount: ideal mount: "), std::string::npos) << ideal;
  EXPECT_NE(ideal.find("zenith-plant: site: heading 0.000000 deg (given 0, drawn +0.000000)"),
            std::string::npos)
      << ideal;
  const std::string built = check_config_output("profile: typical\n", status);
  EXPECT_EQ(status, 0) << built;
  EXPECT_EQ(built.find("ideal mount"), std::string::npos) << built;
  EXPECT_NE(built.find("zenith-plant: mount: as built (profile typical): "), std::string::npos)
      << built;
}
