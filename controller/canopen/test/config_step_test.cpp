// Configuration steps: values by type, report texts, and NodeConfigurator running a list
// through its SDO channel against a scripted server.
#include <gtest/gtest.h>

#include "can_frames/frames/sdo.hpp"
#include "controller/canopen/node_configurator.hpp"
#include "controller/canopen/startup_plan.hpp"

namespace zenith::ctl::canopen {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(ConfigStep, NumericValueSignExtendsByType) {
  EXPECT_EQ(numeric_value(ValueType::kI8, 0xF8), -8);
  EXPECT_EQ(numeric_value(ValueType::kU8, 0x1F8), 0xF8);
  EXPECT_EQ(numeric_value(ValueType::kI16, 0xFFFF), -1);
  EXPECT_EQ(numeric_value(ValueType::kU16, 0x12345), 0x2345);
  EXPECT_EQ(numeric_value(ValueType::kI32, 0x80000000u), -2147483648LL);
  EXPECT_EQ(numeric_value(ValueType::kU32, 0x80000000u), 2147483648LL);
}

TEST(ConfigStep, ListCapacityIsFixed) {
  StepList list;
  for (std::size_t i = 0; i < StepList::kCapacity; ++i) {
    EXPECT_TRUE(list.push(ConfigStep::write("x", 0x2000, 0, ValueType::kU8, 1)));
  }
  EXPECT_FALSE(list.push(ConfigStep::write("x", 0x2000, 0, ValueType::kU8, 1)));
  EXPECT_EQ(list.size(), StepList::kCapacity);
}

StepReport report(const ConfigStep& step, StepOutcome outcome) {
  StepReport r;
  r.node = 0x12;
  r.node_label = "ENC2";
  r.step = step;
  r.outcome = outcome;
  return r;
}

TEST(ConfigStep, ReportsSayNodeObjectStepAndReason) {
  std::array<char, 256> buf{};
  StepReport r =
      report(ConfigStep::expect("encoder resolution", 0x6001, 0, ValueType::kU32, 65536, 65536),
             StepOutcome::kUnexpectedValue);
  r.value_read = 4096;
  r.sdo.value = 4096;
  EXPECT_EQ(format_step_report(r, buf),
            "ENC2 0x6001:00 encoder resolution: read 4096, expected 65536");

  r = report(ConfigStep::expect("range", 0x2000, 3, ValueType::kI16, -5, 5),
             StepOutcome::kUnexpectedValue);
  r.value_read = -6;
  EXPECT_EQ(format_step_report(r, buf), "ENC2 0x2000:03 range: read -6, expected -5..5");

  r = report(ConfigStep::expect("device type", 0x1000, 0, ValueType::kU32, 406, 406, 0xFFFF),
             StepOutcome::kUnexpectedValue);
  r.sdo.value = 0x00020192;
  r.value_read = 0x192;
  EXPECT_EQ(format_step_report(r, buf),
            "ENC2 0x1000:00 device type: read 0x00020192 (bits 0xFFFF = 402), expected 406");

  r = report(ConfigStep::write("cyclic timer", 0x6200, 0, ValueType::kU16, 10),
             StepOutcome::kSdoFailed);
  r.sdo.outcome = SdoOutcome::kAborted;
  r.sdo.abort_code = 0x06010002;
  EXPECT_EQ(format_step_report(r, buf),
            "ENC2 0x6200:00 cyclic timer: write 10 refused: SDO abort 0x06010002 "
            "write_of_read_only (Attempt to write a read-only object)");

  r.sdo.outcome = SdoOutcome::kTimeout;
  r.sdo.attempts = 3;
  EXPECT_EQ(format_step_report(r, buf),
            "ENC2 0x6200:00 cyclic timer: write 10: no SDO answer after 3 attempts");

  r = report(ConfigStep::write("mode", 0x6060, 0, ValueType::kI8, 0xF8), StepOutcome::kOk);
  EXPECT_EQ(format_step_report(r, buf), "ENC2 0x6060:00 mode: write -8 ok");

  std::array<char, 12> tiny{};
  EXPECT_EQ(format_step_report(r, tiny), "ENC2 0x6060");  // cut to fit, NUL-terminated
  EXPECT_EQ(tiny[11], '\0');
}

/// A server that answers each request from a script of values (reads) or confirms (writes).
struct ScriptedServer {
  std::uint8_t node = 1;
  std::vector<std::uint32_t> reads;  ///< answers to successive reads
  std::size_t next_read = 0;
  std::uint32_t abort_on_index = 0;

  bool answer(const can::CanFrame& request, can::CanFrame& response) {
    can::SdoUploadRequest up;
    can::SdoDownloadRequest down;
    if (can::decode(request, up).ok()) {
      if (up.index == abort_on_index) return abort(up.index, up.subindex, response);
      response = can::encode(
          can::SdoUploadResponse{node, up.index, up.subindex, 0, reads.at(next_read++)});
      return true;
    }
    if (can::decode(request, down).ok()) {
      if (down.index == abort_on_index) return abort(down.index, down.subindex, response);
      response = can::encode(can::SdoDownloadResponse{node, down.index, down.subindex});
      return true;
    }
    return false;  // aborts from the client
  }
  bool abort(std::uint16_t index, std::uint8_t sub, can::CanFrame& response) const {
    can::SdoAbort a;
    a.node = node;
    a.index = index;
    a.subindex = sub;
    a.code = 0x06020000;
    response = can::encode(a);
    return true;
  }
};

/// Answers everything the configurator sent since the last call, 1 ms later.
void serve(NodeConfigurator& c, ScriptedServer& server, ArrayFrameOutput<64>& out,
           std::int64_t& t) {
  for (int guard = 0; guard < 100 && out.size() > 0; ++guard) {
    ArrayFrameOutput<64> requests = out;
    out.clear();
    for (const can::CanFrame& f : requests) {
      can::CanFrame response;
      if (server.answer(f, response)) {
        t += kMs;
        c.on_sdo_frame(can::TimedFrame{response, t}, out);
      }
    }
  }
}

TEST(NodeConfigurator, RunsEveryStepInOrderAtBusSpeed) {
  const NodeSlots slots(can::kDefaultNodeMap);
  NodeConfigurator c(slots[drive_slot(0)], SdoTiming{});
  ScriptedServer server;
  server.reads = {0x00020192, 8,          0x201,      2, 0x60400010, 0x607A0020, 0x40000181, 2,
                  0x60410010, 0x60640020, 0x40000281, 2, 0x606C0020, 0x60F40020};
  c.load(drive_steps(StartupConfig{}, 1));
  ArrayFrameOutput<64> out;
  std::int64_t t = 0;
  c.run(0, -1, t, out);
  serve(c, server, out, t);
  EXPECT_EQ(c.state(), ConfiguratorState::kDone) << c.last_report().step.name;
  EXPECT_EQ(c.steps_done(), static_cast<int>(c.steps().size()));
  EXPECT_EQ(server.next_read, server.reads.size());
  EXPECT_EQ(c.last_report().step.index, 0x1017);
}

TEST(NodeConfigurator, ASettlingValueIsReadAgainThenAccepted) {
  const NodeSlots slots(can::kDefaultNodeMap);
  NodeConfigurator c(slots[drive_slot(0)], SdoTiming{});
  StepList list;
  ConfigStep mode = ConfigStep::expect("mode display", 0x6061, 0, ValueType::kI8, 8, 8);
  mode.read_attempts = 3;
  mode.reread_interval_ns = 10 * kMs;
  list.push(mode);
  c.load(list);
  ScriptedServer server;
  server.reads = {0xFF, 0, 8};  // -1, 0, then CSP
  ArrayFrameOutput<64> out;
  std::int64_t t = 0;
  c.run(0, -1, t, out);
  serve(c, server, out, t);
  EXPECT_EQ(c.state(), ConfiguratorState::kRunning);
  c.advance(t + 5 * kMs, out);
  EXPECT_EQ(out.size(), 0u) << "waits the interval";
  t += 10 * kMs;
  c.advance(t, out);
  serve(c, server, out, t);
  t += 10 * kMs;
  c.advance(t, out);
  serve(c, server, out, t);
  EXPECT_EQ(c.state(), ConfiguratorState::kDone);
  EXPECT_EQ(c.last_report().value_read, 8);
}

TEST(NodeConfigurator, FirstFailureStopsTheRunAndIsKept) {
  const NodeSlots slots(can::kDefaultNodeMap);
  NodeConfigurator c(slots[encoder_slot(1)], SdoTiming{});
  c.load(encoder_steps(StartupConfig{}, 0x12, 65536));
  ScriptedServer server;
  server.node = 0x12;
  server.reads = {0x00010196, 65536, 0x40000192, 1, 0x60040020};
  server.abort_on_index = 0x6200;
  ArrayFrameOutput<64> out;
  std::int64_t t = 0;
  c.run(0, -1, t, out);
  serve(c, server, out, t);
  EXPECT_EQ(c.state(), ConfiguratorState::kFailed);
  EXPECT_EQ(c.steps_done(), 5);
  const StepReport& r = c.last_report();
  EXPECT_EQ(r.node, 0x12);
  EXPECT_EQ(r.step.index, 0x6200);
  EXPECT_EQ(r.sdo.abort_code, 0x06020000u);
  std::array<char, 200> buf{};
  EXPECT_EQ(format_step_report(r, buf),
            "ENC2 0x6200:00 cyclic timer: write 10 refused: SDO abort 0x06020000 "
            "object_does_not_exist (Object does not exist in the object dictionary)");
}

TEST(StartupPlan, DeviceTypeFirstHeartbeatLast) {
  const StartupConfig c;
  for (const StepList& list : {drive_steps(c, 2), encoder_steps(c, 0x13, 4096)}) {
    ASSERT_GE(list.size(), 3u);
    EXPECT_EQ(list[0].index, 0x1000);
    EXPECT_EQ(list[0].action, StepAction::kExpect);
    EXPECT_EQ(list[list.size() - 1].index, 0x1017);
    EXPECT_EQ(list[list.size() - 1].value, 100u);
  }
  const StepList enc = encoder_steps(c, 0x13, 4096);
  EXPECT_EQ(enc[1].index, 0x6001);
  EXPECT_EQ(enc[1].min, 4096);
  EXPECT_EQ(enc[1].max, 4096);
  EXPECT_EQ(enc[2].min, 0x193) << "TPDO1 COB-ID of node 0x13";
  const StepList drive = drive_steps(c, 2);
  EXPECT_EQ(drive[3].min, 0x202) << "RPDO1 COB-ID of node 2";
}

}  // namespace
}  // namespace zenith::ctl::canopen
