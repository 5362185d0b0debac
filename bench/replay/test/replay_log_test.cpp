// Loading a log: sides by the node map, times from the first frame, unknown identifiers and
// malformed lines reported, clear errors for files that are not logs.
#include "bench/replay/replay_log.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "bench/replay/test/replay_test_util.hpp"
#include "can_frames/log/frame_text.hpp"

namespace zenith::bench::replay {
namespace {

using test::kLogStartNs;
using test::LogText;
using ::testing::HasSubstr;

can::CanFrame frame(std::string_view text) {
  can::CanFrame f;
  std::string error;
  EXPECT_TRUE(can::parse_frame(text, f, &error)) << text << ": " << error;
  return f;
}

TEST(Classify, EachFrameOfZenithsBusBySender) {
  const struct {
    const char* frame;
    Side side;
  } cases[] = {
      // controller: NMT, SYNC, RPDO1 to drives, SDO requests to any plant node
      {"000#0100", Side::kController},
      {"080#", Side::kController},
      {"080#05", Side::kController},
      {"201#0F0000100000", Side::kController},
      {"203#0F0000100000", Side::kController},
      {"601#4000100000000000", Side::kController},
      {"613#4000600000000000", Side::kController},
      // plant: encoder TPDO1, drive TPDO1/2, EMCY, SDO responses, heartbeats and boot-ups
      {"191#39300000", Side::kPlant},
      {"193#39300000", Side::kPlant},
      {"181#370200100000", Side::kPlant},
      {"282#0000000000000000", Side::kPlant},
      {"081#1023000000000000", Side::kPlant},
      {"092#1023000000000000", Side::kPlant},
      {"581#4300100092010200", Side::kPlant},
      {"593#6000600000000000", Side::kPlant},
      {"701#00", Side::kPlant},
      {"713#05", Side::kPlant},
      // unknown: other nodes, PDOs a role does not have, other function codes, odd flags
      {"184#370200100000", Side::kUnknown},      // TPDO1 of node 4, not in the map
      {"291#0000000000000000", Side::kUnknown},  // TPDO2 of an encoder
      {"211#0F0000100000", Side::kUnknown},      // RPDO1 to an encoder
      {"204#0F0000100000", Side::kUnknown},
      {"604#4000100000000000", Side::kUnknown},
      {"704#05", Side::kUnknown},  // a heartbeat of a node not in the map
      {"77F#05", Side::kUnknown},
      {"100#00", Side::kUnknown},                     // TIME
      {"380#00", Side::kUnknown},                     // TPDO3 function code
      {"7E5#0400000000000000", Side::kUnknown},       // LSS
      {"00000181#370200100000", Side::kUnknown},      // extended id
      {"181#R", Side::kUnknown},                      // remote request for a TPDO
      {"20000080#0000000000000000", Side::kUnknown},  // error frame
  };
  for (const auto& c : cases) {
    EXPECT_EQ(classify(frame(c.frame)), c.side) << c.frame;
  }
}

TEST(Classify, UsesTheGivenNodeMapAndTheControllersHeartbeat) {
  BusRoles roles;
  roles.nodes.drive_nodes = {5, 6, 7};
  roles.nodes.encoder_nodes = {0x21, 0x22, 0x23};
  EXPECT_EQ(classify(frame("205#0F0000100000"), roles), Side::kController);
  EXPECT_EQ(classify(frame("201#0F0000100000"), roles), Side::kUnknown);
  EXPECT_EQ(classify(frame("1A1#39300000"), roles), Side::kPlant);
  EXPECT_EQ(classify(frame("191#39300000"), roles), Side::kUnknown);
  EXPECT_EQ(classify(frame("77F#05"), roles), Side::kUnknown);
  roles.controller_node = 0x7F;
  EXPECT_EQ(classify(frame("77F#05"), roles), Side::kController);
  EXPECT_EQ(classify(frame("77E#05"), roles), Side::kUnknown);
}

TEST(LoadLog, TimesFromTheFirstFrameSidesAndLineNumbers) {
  LogText text;
  text.line("# recorded on the antenna");
  text.frame(kLogStartNs + 1'000, can::encode(can::NmtFrame{can::NmtCommand::kStart, 0}), "can0");
  text.frame(kLogStartNs + 501'000, can::encode(can::Heartbeat{0x11, can::NmtState::kOperational}),
             "can0");
  text.frame(kLogStartNs + 10'001'000, can::encode(can::Sync{1}), "can0");
  text.frame(kLogStartNs + 10'201'000, can::encode(can::DriveStatus{2, 0x0237, -5}), "can0");
  text.frame(kLogStartNs + 12'001'000, can::encode(can::DriveCommand{2, 0x000F, -5}), "can0");
  const RecordedLog log = load_log(text.write(test::test_dir() / "run.log"));
  const std::vector<LoggedFrame> frames = test::frames_of(log);

  ASSERT_EQ(log.frames.size(), 5u);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(log.start_ns, kLogStartNs + 1'000);
  const std::int64_t t[] = {0, 500'000, 10'000'000, 10'200'000, 12'000'000};
  const Side side[] = {Side::kController, Side::kPlant, Side::kController, Side::kPlant,
                       Side::kController};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].t_ns, t[i]) << i;
    EXPECT_EQ(frames[i].side, side[i]) << i;
    EXPECT_EQ(frames[i].line_number, i + 2) << i;  // line 1 is the comment
    EXPECT_EQ(frames[i].iface, "can0");
  }
  EXPECT_EQ(log.frames.back().line_number, 6u);
  EXPECT_EQ(frames[4].frame, can::encode(can::DriveCommand{2, 0x000F, -5}));
  EXPECT_EQ(log.plant_frames, 2u);
  EXPECT_EQ(log.controller_frames, 3u);
  EXPECT_EQ(log.unknown_frames, 0u);
  EXPECT_TRUE(log.unknown_ids.empty());
  EXPECT_EQ(log.malformed_lines, 0u);
}

TEST(LoadLog, UnknownIdentifiersAreKeptAndCountedPerId) {
  LogText text;
  text.frame(kLogStartNs, can::encode(can::Sync{1}));
  text.line("(1700000000.001000) zenith0 123#01");
  text.line("(1700000000.002000) zenith0 704#05");
  text.line("(1700000000.003000) zenith0 123#02");
  text.line("(1700000000.004000) zenith0 1ABCDEF0#00");
  text.line("(1700000000.005000) zenith0 123#R");
  text.line("(1700000000.006000) zenith0 20000080#0000000000000000");
  const RecordedLog log = load_log(text.write(test::test_dir() / "unknown.log"));
  const std::vector<LoggedFrame> frames = test::frames_of(log);

  ASSERT_EQ(log.frames.size(), 7u);  // kept, in order
  ASSERT_EQ(frames.size(), 7u);
  EXPECT_EQ(frames[1].side, Side::kUnknown);
  EXPECT_EQ(frames[1].frame.id, 0x123u);
  EXPECT_EQ(log.unknown_frames, 6u);
  EXPECT_EQ(log.controller_frames, 1u);
  const std::map<std::uint32_t, std::size_t> expected{
      {0x123, 2}, {0x704, 1}, {0x9ABCDEF0, 1}, {0x40000123, 1}, {0x20000080, 1}};
  EXPECT_EQ(log.unknown_ids, expected);
}

TEST(LoadLog, MalformedLinesAreCountedWithTheirLineNumbersAndSkipped) {
  LogText text;
  text.frame(kLogStartNs, can::encode(can::Sync{1}));  // 1
  text.line("(1700000000.001000) zenith0 201#0F00");   // 2: fine here, bad for the codec
  text.line("(1700000000.002000) zenith0 1G1#00");     // 3
  text.line("");                                       // 4: skipped, not an error
  text.line("(1700000000.003000) zenith0");            // 5
  text.frame(kLogStartNs + 4'000'000, can::encode(can::Sync{2}));  // 6
  text.line("1700000000.005000 zenith0 080#03");                   // 7
  const RecordedLog log = load_log(text.write(test::test_dir() / "bad.log"));

  EXPECT_EQ(log.frames.size(), 3u);
  EXPECT_EQ(log.frames.back().line_number, 6u);
  EXPECT_EQ(log.malformed_lines, 3u);
  ASSERT_EQ(log.errors.size(), 3u);
  EXPECT_EQ(log.errors[0].line_number, 3u);
  EXPECT_THAT(log.errors[0].message, HasSubstr("not a hex digit"));
  EXPECT_EQ(log.errors[1].line_number, 5u);
  EXPECT_EQ(log.errors[2].line_number, 7u);
}

TEST(LoadLog, InterfacesAreRemapped) {
  LogText text;
  text.frame(kLogStartNs, can::encode(can::Sync{1}), "can0");
  text.frame(kLogStartNs + 1000, can::encode(can::Sync{2}), "can1");
  can::InterfaceMap map;
  map.add("can0", "vcan0");
  const RecordedLog log = load_log(text.write(test::test_dir() / "ifaces.log"), map);
  const std::vector<LoggedFrame> frames = test::frames_of(log);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].iface, "vcan0");
  EXPECT_EQ(frames[1].iface, "can1");
}

std::string load_error(const std::filesystem::path& path) {
  try {
    load_log(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for " << path;
  return {};
}

TEST(LoadLog, AMissingFileOrADirectoryIsAnErrorNamingIt) {
  const auto dir = test::test_dir();
  const auto missing = dir / "no-such.log";
  EXPECT_THAT(load_error(missing), HasSubstr(missing.string()));
  EXPECT_THAT(load_error(missing), HasSubstr("No such file"));
  EXPECT_THAT(load_error(dir), HasSubstr(dir.string()));
  EXPECT_THAT(load_error(dir), HasSubstr("is a directory"));
}

TEST(LoadLog, ALogWithoutAnyFrameIsAnError) {
  const auto dir = test::test_dir();
  const auto empty = LogText{}.write(dir / "empty.log");
  EXPECT_THAT(load_error(empty), HasSubstr(empty.string()));
  EXPECT_THAT(load_error(empty), HasSubstr("holds no CAN frame (0 lines, 0 malformed)"));

  LogText garbage;
  garbage.line("# only a comment");
  garbage.line("this is not a log");
  const auto bad = garbage.write(dir / "garbage.log");
  EXPECT_THAT(load_error(bad), HasSubstr("holds no CAN frame (2 lines, 1 malformed; line 2: "));
}

TEST(SideNames, ForReports) {
  EXPECT_EQ(to_string(Side::kPlant), "plant");
  EXPECT_EQ(to_string(Side::kController), "controller");
  EXPECT_EQ(to_string(Side::kUnknown), "unknown");
}

}  // namespace
}  // namespace zenith::bench::replay
