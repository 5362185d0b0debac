// describe(): the one-line text of zenith-candump --decode, exact.
#include "can_frames/frames/describe.hpp"

#include <gtest/gtest.h>

#include <string>

#include "can_frames/frames/test/frame_examples.hpp"

namespace zenith::can {
namespace {

using testing::make_frame;

struct DescribeCase {
  CanFrame frame;
  std::string text;
};

TEST(Describe, DefaultConfig) {
  const DescribeCase cases[] = {
      {make_frame(0x191, {0x39, 0x30, 0, 0}), "ENC1_POSITION position=12345 counts (67.81°)"},
      {make_frame(0x193, {0x00, 0xC0, 0, 0}), "ENC3_POSITION position=49152 counts (-90.00°)"},
      {make_frame(0x000, {0x01, 0x00}), "NMT command=start node=all"},
      {make_frame(0x000, {0x81, 0x03}), "NMT command=reset_node node=3"},
      {make_frame(0x080, {}), "SYNC"},
      {make_frame(0x080, {17}), "SYNC counter=17"},
      {make_frame(0x702, {0x05}), "DRIVE2_HEARTBEAT state=operational"},
      {make_frame(0x711, {0x00}), "ENC1_HEARTBEAT state=boot_up"},
      {make_frame(0x740, {0x7F}), "NODE64_HEARTBEAT state=pre_operational"},
      {make_frame(0x081, {0x11, 0x86, 0x20, 1, 2, 3, 4, 5}),
       "DRIVE1_EMCY error_code=0x8611 error_register=0x20 manufacturer_data=01 02 03 04 05"},
      {make_frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x08, 0, 0, 0}),
       "DRIVE1_SDO_CLIENT download_request index=0x6060 subindex=0x00 size=1 value=0x08 (8)"},
      {make_frame(0x611, {0x40, 0x01, 0x60, 0x00, 0, 0, 0, 0}),
       "ENC1_SDO_CLIENT upload_request index=0x6001 subindex=0x00"},
      {make_frame(0x591, {0x43, 0x01, 0x60, 0x00, 0x00, 0x00, 0x01, 0x00}),
       "ENC1_SDO_SERVER upload_response index=0x6001 subindex=0x00 size=4 value=0x00010000 "
       "(65536)"},
      {make_frame(0x581, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0}),
       "DRIVE1_SDO_SERVER download_response index=0x6060 subindex=0x00"},
      {make_frame(0x581, {0x80, 0x60, 0x60, 0x00, 0x00, 0x00, 0x02, 0x06}),
       "DRIVE1_SDO_SERVER abort index=0x6060 subindex=0x00 abort_code=0x06020000 "
       "(object_does_not_exist)"},
      {make_frame(0x601, {0x80, 0x60, 0x60, 0x00, 0x78, 0x56, 0x34, 0x12}),
       "DRIVE1_SDO_CLIENT abort index=0x6060 subindex=0x00 abort_code=0x12345678 (unlisted)"},
      {make_frame(0x201, {0x0F, 0x00, 0x00, 0x00, 0x04, 0x00}),
       "DRIVE1_COMMAND controlword=0x000F target_position=262144 pu (90.00°)"},
      {make_frame(0x182, {0x37, 0x02, 0x00, 0x00, 0xF8, 0xFF}),
       "DRIVE2_STATUS statusword=0x0237 position_actual=-524288 pu (-180.00°)"},
      {make_frame(0x283, {0x00, 0x00, 0x01, 0x00, 0x0C, 0x00, 0x00, 0x00}),
       "DRIVE3_VELOCITY velocity_actual=65536 pu/s (22.50°/s) following_error=12 pu (0.0041°)"},
      {make_frame(0x1A1, {0xB5, 0xDE, 0xD7, 0x11, 0x03, 0x11}),
       "RCV_LEVEL level=-85.23 dBm cn0=45.67 dB-Hz locked=1 level_valid=1 interference=0 "
       "counter=17"},
      {make_frame(0x721, {0x7F}), "RCV_HEARTBEAT state=pre_operational"},
      {make_frame(0x5A1, {0x4B, 0x10, 0x21, 0x00, 0x64, 0x00, 0x00, 0x00}),
       "RCV_SDO_SERVER upload_response index=0x2110 subindex=0x00 size=2 value=0x0064 (100)"},
      // Failures and unknowns.
      {make_frame(0x181, {0x37, 0x02, 0x00, 0x00}),
       "DRIVE1_STATUS wrong_length: 4 bytes 37 02 00 00"},
      {make_frame(0x000, {0x09, 0x00}), "NMT bad_value at byte 0: 2 bytes 09 00"},
      {make_frame(0x1A1, {0xB5, 0xDE, 0xD7, 0x11, 0x03}),
       "RCV_LEVEL wrong_length: 5 bytes B5 DE D7 11 03"},
      {make_frame(0x1A1, {0xB5, 0xDE, 0xD7, 0x11, 0x83, 0x11}),
       "RCV_LEVEL bad_value at byte 4: 6 bytes B5 DE D7 11 83 11"},
      {make_frame(0x191, {}, kFlagRtr), "ENC1_POSITION unsupported: remote request"},
      {make_frame(0x601, {0x00, 0, 0, 0, 0, 0, 0, 0}),
       "DRIVE1_SDO_CLIENT unsupported: 8 bytes 00 00 00 00 00 00 00 00"},
      {make_frame(0x123, {0x01, 0x02}), "unknown id=0x123 len=2 data=01 02"},
      {make_frame(0x100, {}), "unknown id=0x100 len=0"},
      {make_frame(0x12345678, {0xAA}, kFlagExtended),
       "unknown id=0x12345678 len=1 extended data=AA"},
      {make_frame(0x004, {0, 0, 0, 0, 0, 0, 0, 0}, kFlagError),
       "error_frame id=0x4 len=8 data=00 00 00 00 00 00 00 00"},
  };
  for (const DescribeCase& c : cases) EXPECT_EQ(describe(c.frame, kDefaultNodeMap), c.text);
}

TEST(Describe, UsesTheConfiguredScaling) {
  CanConfig config;
  config.encoders[0] = {1u << 12, 1024, AngleRange::kZeroToTwoPi};
  config.drive.pu_per_rev = 3600;
  EXPECT_EQ(describe(make_frame(0x191, {0x00, 0x00, 0, 0}), config),
            "ENC1_POSITION position=0 counts (270.00°)");
  EXPECT_EQ(describe(make_frame(0x201, {0x0F, 0x00, 0x84, 0x03, 0x00, 0x00}), config),
            "DRIVE1_COMMAND controlword=0x000F target_position=900 pu (90.00°)");
}

TEST(Describe, LenAbove8ShowsOnly8Bytes) {
  CanFrame f = make_frame(0x123, {1, 2, 3, 4, 5, 6, 7, 8});
  f.len = 12;
  EXPECT_EQ(describe(f, kDefaultNodeMap), "unknown id=0x123 len=12 data=01 02 03 04 05 06 07 08");
}

}  // namespace
}  // namespace zenith::can
