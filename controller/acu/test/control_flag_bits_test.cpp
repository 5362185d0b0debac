// AcuTelemetry.control_flags: each of the law's flags on its own bit, as the contract says.
#include <gtest/gtest.h>

#include "controller/acu/telemetry_fill.hpp"

namespace zenith::ctl {
namespace {

TEST(ControlFlagBits, EachFlagSetsItsOwnBitAndNoOther) {
  EXPECT_EQ(control_flag_bits(ControlFlags{}), 0u);
  const std::pair<bool ControlFlags::*, std::uint32_t> cases[] = {
      {&ControlFlags::rate_limited, 1u},        {&ControlFlags::accel_limited, 2u},
      {&ControlFlags::workspace_limited, 4u},   {&ControlFlags::joint_limited, 8u},
      {&ControlFlags::integrator_clamped, 16u}, {&ControlFlags::estimate_invalid, 32u},
      {&ControlFlags::estimate_fallback, 64u}};
  std::uint32_t all = 0;
  ControlFlags every;
  for (const auto& [flag, bit] : cases) {
    ControlFlags f;
    f.*flag = true;
    EXPECT_EQ(control_flag_bits(f), bit);
    every.*flag = true;
    all |= bit;
  }
  EXPECT_EQ(control_flag_bits(every), all);
}

}  // namespace
}  // namespace zenith::ctl
