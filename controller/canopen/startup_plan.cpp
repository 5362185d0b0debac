#include "controller/canopen/startup_plan.hpp"

#include "can_frames/frames/canopen_ids.hpp"

namespace zenith::ctl::canopen {
namespace {

using V = ValueType;

ConfigStep expect_equal(std::string_view name, std::uint16_t index, std::uint8_t sub,
                        ValueType type, std::int64_t value, std::uint32_t mask = 0xFFFFFFFF) {
  return ConfigStep::expect(name, index, sub, type, value, value, mask);
}

ConfigStep expect_cob_id(std::string_view name, std::uint16_t index, std::uint32_t id) {
  // Valid (bit 31 clear) on the predefined identifier.
  return expect_equal(name, index, 1, V::kU32, id, kCobIdCheckMask);
}

}  // namespace

StepList drive_steps(const StartupConfig& c, std::uint8_t node) {
  StepList s;
  s.push(expect_equal("device type: CiA 402", 0x1000, 0, V::kU32, kProfileDrive, 0xFFFF));
  s.push(ConfigStep::write("modes of operation: CSP", 0x6060, 0, V::kI8,
                           static_cast<std::uint8_t>(kModeCsp)));
  ConfigStep mode = expect_equal("modes of operation display", 0x6061, 0, V::kI8, kModeCsp);
  mode.read_attempts = c.mode_display_reads;
  mode.reread_interval_ns = c.mode_display_reread_ns;
  s.push(mode);
  // The master decodes the PDOs with fixed layouts: check that the drive has exactly those.
  s.push(expect_cob_id("RPDO1 COB-ID", 0x1400, can::kIdRpdo1Base + node));
  s.push(expect_equal("RPDO1 mapped objects", 0x1600, 0, V::kU8, 2));
  s.push(expect_equal("RPDO1 mapping 1: controlword", 0x1600, 1, V::kU32, 0x60400010));
  s.push(expect_equal("RPDO1 mapping 2: target position", 0x1600, 2, V::kU32, 0x607A0020));
  s.push(expect_cob_id("TPDO1 COB-ID", 0x1800, can::kIdTpdo1Base + node));
  s.push(expect_equal("TPDO1 mapped objects", 0x1A00, 0, V::kU8, 2));
  s.push(expect_equal("TPDO1 mapping 1: statusword", 0x1A00, 1, V::kU32, 0x60410010));
  s.push(expect_equal("TPDO1 mapping 2: position actual", 0x1A00, 2, V::kU32, 0x60640020));
  s.push(expect_cob_id("TPDO2 COB-ID", 0x1801, can::kIdTpdo2Base + node));
  s.push(expect_equal("TPDO2 mapped objects", 0x1A01, 0, V::kU8, 2));
  s.push(expect_equal("TPDO2 mapping 1: velocity actual", 0x1A01, 1, V::kU32, 0x606C0020));
  s.push(expect_equal("TPDO2 mapping 2: following error", 0x1A01, 2, V::kU32, 0x60F40020));
  s.push(ConfigStep::write("TPDO1 transmission type: every SYNC", 0x1800, 2, V::kU8, 1));
  s.push(ConfigStep::write("TPDO2 transmission type: every SYNC", 0x1801, 2, V::kU8, 1));
  s.push(
      ConfigStep::write("following error window", 0x6065, 0, V::kU32, c.following_error_window_pu));
  s.push(ConfigStep::write("following error time out", 0x6066, 0, V::kU16,
                           c.following_error_timeout_ms));
  s.push(ConfigStep::write("RPDO1 timeout (event timer)", 0x1400, 5, V::kU16, c.rpdo_timeout_ms));
  s.push(ConfigStep::write("producer heartbeat time", 0x1017, 0, V::kU16, c.heartbeat_producer_ms));
  return s;
}

StepList encoder_steps(const StartupConfig& c, std::uint8_t node,
                       std::uint32_t expected_counts_per_rev) {
  StepList s;
  s.push(expect_equal("device type: CiA 406", 0x1000, 0, V::kU32, kProfileEncoder, 0xFFFF));
  s.push(expect_equal("encoder resolution (counts per revolution)", 0x6001, 0, V::kU32,
                      expected_counts_per_rev));
  s.push(expect_cob_id("TPDO1 COB-ID", 0x1800, can::kIdTpdo1Base + node));
  s.push(expect_equal("TPDO1 mapped objects", 0x1A00, 0, V::kU8, 1));
  s.push(expect_equal("TPDO1 mapping 1: position value", 0x1A00, 1, V::kU32, 0x60040020));
  s.push(ConfigStep::write("cyclic timer", 0x6200, 0, V::kU16, c.encoder_cyclic_timer_ms));
  s.push(
      ConfigStep::write("TPDO1 transmission type", 0x1800, 2, V::kU8, c.encoder_transmission_type));
  s.push(ConfigStep::write("producer heartbeat time", 0x1017, 0, V::kU16, c.heartbeat_producer_ms));
  return s;
}

}  // namespace zenith::ctl::canopen
