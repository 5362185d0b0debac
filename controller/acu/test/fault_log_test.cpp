// The fault log: what the loop pushes (never writing itself), the lines the log's thread writes,
// and the records FaultWatch derives from the core when a fault latches.
#include "controller/acu/fault_log.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "controller/acu/acu_core.hpp"
#include "controller/acu/fault_events.hpp"
#include "controller/acu/test/in_process_plant.hpp"
#include "controller/config/acu_config.hpp"
#include "plant/core/plant_setup.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl {
namespace {

/// A temporary file standing in for stderr, read back whole.
class LogFile {
 public:
  LogFile() : file_(std::tmpfile()) {}
  ~LogFile() { std::fclose(file_); }
  LogFile(const LogFile&) = delete;
  LogFile& operator=(const LogFile&) = delete;
  std::FILE* get() const { return file_; }
  std::string text() const {
    std::fflush(file_);
    std::string out;
    std::rewind(file_);
    char buf[512];
    while (std::fgets(buf, sizeof(buf), file_) != nullptr) out += buf;
    std::fseek(file_, 0, SEEK_END);
    return out;
  }

 private:
  std::FILE* file_;
};

FaultEvent latched(std::uint32_t bit, std::uint8_t sources, std::uint8_t reaction) {
  FaultEvent e;
  e.kind = FaultEventKind::kLatched;
  e.faults = bit;
  e.sources = sources;
  e.reaction = reaction;
  e.t_ns = 1'505'000'000;
  e.cycle = 150;
  return e;
}

TEST(FaultLogFormat, ALatchNamesTimeCauseSourcesAndReaction) {
  EXPECT_EQ(format_fault_event(latched(fault_bit(FaultCode::kEncoderFramesMissing), 0b010, 1)),
            "zenith-acu: fault at 1.505000000 s (cycle 150): encoder_frames_missing (leg 2), "
            "reaction hold");
  EXPECT_EQ(format_fault_event(latched(fault_bit(FaultCode::kHeartbeatLost), 0b1001, 2)),
            "zenith-acu: fault at 1.505000000 s (cycle 150): heartbeat_lost (node DRIVE1,ENC1), "
            "reaction quick_stop");
  FaultEvent foreign = latched(kFaultForeignRpdo, 0, 3);
  foreign.cob_id = 0x201;
  EXPECT_EQ(format_fault_event(foreign),
            "zenith-acu: fault at 1.505000000 s (cycle 150): foreign_rpdo (COB-ID 0x201, another "
            "node on a drive's RPDO), reaction disable");
}

TEST(FaultLogFormat, ResetsAndLateSyncs) {
  FaultEvent e = latched(kFaultDriveNotEnabled | fault_bit(FaultCode::kDriveFault), 0, 0);
  e.kind = FaultEventKind::kCleared;
  EXPECT_EQ(format_fault_event(e),
            "zenith-acu: fault reset at 1.505000000 s (cycle 150): cleared "
            "drive_fault,drive_not_enabled");
  e.kind = FaultEventKind::kResetRefused;
  e.text = "encoder frame missing";
  e.reaction = 1;
  EXPECT_EQ(format_fault_event(e),
            "zenith-acu: fault reset at 1.505000000 s (cycle 150) refused: encoder frame missing; "
            "still latched drive_fault,drive_not_enabled, reaction hold");
  e.kind = FaultEventKind::kSyncLate;
  e.value = 2'345'000;
  e.count = 7;
  EXPECT_EQ(format_fault_event(e),
            "zenith-acu: SYNC late at 1.505000000 s (cycle 150): on the bus 2.345 ms after its "
            "deadline; 7 late so far (limit 1 ms, TIM-1)");
  e.value = -1;
  EXPECT_NE(format_fault_event(e).find("not on the bus within its cycle"), std::string::npos);
}

TEST(FaultLog, ThePusherNeverWritesTheLogDoes) {
  LogFile out;
  FaultEventRing ring;
  FaultLog log(ring, out.get(), FaultLog::Mode::kManual);
  const long before = zenith::testing::allocation_count();
  ASSERT_TRUE(ring.push(latched(fault_bit(FaultCode::kFollowingError), 0b100, 2)));
  EXPECT_EQ(zenith::testing::allocation_count() - before, 0) << "push allocates";
  EXPECT_EQ(out.text(), "") << "nothing written by the pushing thread";
  EXPECT_EQ(log.drain(), 1u);
  EXPECT_EQ(out.text(),
            "zenith-acu: fault at 1.505000000 s (cycle 150): following_error (leg 3), reaction "
            "quick_stop\n");
}

TEST(FaultLog, AFullRingRefusesAndTheLogSaysHowManyItLost) {
  LogFile out;
  FaultEventRing ring;
  FaultLog log(ring, out.get(), FaultLog::Mode::kManual);
  for (std::size_t i = 0; i < FaultEventRing::kCapacity; ++i) {
    ASSERT_TRUE(ring.push(latched(fault_bit(FaultCode::kCommandLimited), 0, 1)));
  }
  EXPECT_FALSE(ring.push(latched(fault_bit(FaultCode::kCommandLimited), 0, 1)));
  EXPECT_FALSE(ring.push(latched(fault_bit(FaultCode::kCommandLimited), 0, 1)));
  EXPECT_EQ(log.drain(), FaultEventRing::kCapacity + 1);
  EXPECT_NE(out.text().find("zenith-acu: 2 fault log records lost"), std::string::npos);
}

TEST(FaultLog, ItsThreadWritesWhileTheRunGoesOn) {
  LogFile out;
  FaultEventRing ring;
  FaultLog log(ring, out.get());
  ASSERT_TRUE(ring.push(latched(fault_bit(FaultCode::kEmcyError), 0b1, 3)));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (log.written() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_NE(out.text().find("emcy_error (node DRIVE1), reaction disable"), std::string::npos);
}

// From the core: a foreign RPDO latches, and the record names its COB-ID and the reaction.
TEST(FaultWatch, RecordsALatchWithItsSourceAndReactionWithoutAllocating) {
  const AcuConfig config = default_acu_config();
  AcuCore core(config);
  plant::PlantSetup setup = plant::default_plant_setup();
  setup.params = plant::profile("ideal");
  testing::InProcessPlant plant(setup, core);
  plant.power_on();
  plant.start_core();
  ASSERT_TRUE(plant.run_cycles_until([&] { return core.phase() == AcuPhase::kHolding; }, 100));
  FaultEventRing ring;
  FaultWatch watch;
  watch.after_cycle(core, 0, ring);
  FaultEvent e;
  EXPECT_FALSE(ring.pop(e)) << "nothing latched yet";

  can::CanFrame foreign;
  foreign.id = 0x202;
  foreign.len = 6;
  core.on_frame({foreign, plant.now(), false}, plant.core_output());
  plant.cycle();
  const long before = zenith::testing::allocation_count();
  watch.after_cycle(core, 1, ring);
  EXPECT_EQ(zenith::testing::allocation_count() - before, 0);
  ASSERT_TRUE(ring.pop(e));
  EXPECT_EQ(e.kind, FaultEventKind::kLatched);
  EXPECT_EQ(e.faults, kFaultForeignRpdo);
  EXPECT_EQ(e.cob_id, 0x202u);
  EXPECT_EQ(e.reaction, static_cast<std::uint8_t>(Reaction::kDisable));
  EXPECT_EQ(e.t_ns, core.sync_ns());
  watch.after_cycle(core, 2, ring);
  // The drives left operation enabled as told: drive_not_enabled follows, nothing else twice.
  while (ring.pop(e)) EXPECT_NE(e.faults, kFaultForeignRpdo);
}

}  // namespace
}  // namespace zenith::ctl
