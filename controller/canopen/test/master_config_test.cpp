// MasterConfig validation and the master's behaviour before start-up.
#include <gtest/gtest.h>

#include <stdexcept>

#include "controller/canopen/canopen_master.hpp"

namespace zenith::ctl::canopen {
namespace {

TEST(MasterConfig, DefaultsAreValid) { EXPECT_EQ(validate(MasterConfig{}), ""); }

TEST(MasterConfig, BadFieldsAreNamed) {
  struct Case {
    void (*change)(MasterConfig&);
    const char* starts_with;
  };
  const Case cases[] = {
      {[](MasterConfig& c) { c.can.nodes.drive_nodes[1] = 0x11; }, "can.nodes"},
      {[](MasterConfig& c) { c.can.encoders[0].counts_per_rev = 100; }, "can.encoders[0]"},
      {[](MasterConfig& c) { c.startup.heartbeat_producer_ms = 0; },
       "startup.heartbeat_producer_ms"},
      {[](MasterConfig& c) { c.startup.heartbeat_timeout_factor = 1; },
       "startup.heartbeat_timeout_factor"},
      {[](MasterConfig& c) { c.startup.rpdo_timeout_ms = 0; }, "startup.rpdo_timeout_ms"},
      {[](MasterConfig& c) { c.startup.sdo.retries = -1; }, "startup.sdo.retries"},
      {[](MasterConfig& c) { c.startup.sdo.response_timeout_ns = 0; },
       "startup.sdo.response_timeout_ns"},
      {[](MasterConfig& c) { c.cycle.sync_counter_overflow = 1; }, "cycle.sync_counter_overflow"},
      {[](MasterConfig& c) { c.drive.fault_reset_attempts = 0; }, "drive.fault_reset_attempts"},
      {[](MasterConfig& c) { c.shutdown.disable_timeout_ns = 0; }, "shutdown.disable_timeout_ns"},
  };
  for (const Case& k : cases) {
    MasterConfig c;
    k.change(c);
    const std::string e = validate(c);
    EXPECT_EQ(e.rfind(k.starts_with, 0), 0u) << e;
    EXPECT_THROW(CanopenMaster{c}, std::invalid_argument);
  }
}

TEST(MasterConfig, HeartbeatConsumerTimeoutIsTheFactorTimesTheProducerTime) {
  StartupConfig s;
  s.heartbeat_producer_ms = 50;
  s.heartbeat_timeout_factor = 4;
  EXPECT_EQ(s.heartbeat_timeout_ns(), 200'000'000);
}

TEST(Master, IdleMasterSendsNothingAndRefusesCommands) {
  CanopenMaster master{MasterConfig{}};
  ArrayFrameOutput<8> out;
  master.cycle(10'000'000, out);
  EXPECT_EQ(out.size(), 0u);
  EXPECT_FALSE(master.enable_drives(0));
  EXPECT_FALSE(master.set_target_pu(0, 1, 0));
  EXPECT_FALSE(master.all_drives_enabled());
  EXPECT_EQ(master.state(), MasterState::kIdle);
  ASSERT_TRUE(master.start(0, out));
  EXPECT_FALSE(master.start(0, out)) << "already starting";
  EXPECT_EQ(out.size(), 6u) << "one probe per node";
}

TEST(Master, RefusedSendsAreCounted) {
  CanopenMaster master{MasterConfig{}};
  ArrayFrameOutput<2> out;
  ASSERT_TRUE(master.start(0, out));
  EXPECT_EQ(master.counters().tx_frames, 2u);
  EXPECT_EQ(master.counters().tx_failed, 4u);
}

}  // namespace
}  // namespace zenith::ctl::canopen
