// Synthetic candump -L logs for the replay tests: a controller run of N cycles with the plant's
// answers, written through can_frames' encoders and log line formatter.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "bench/replay/cycles.hpp"
#include "can_frames/frames/nmt.hpp"
#include "can_frames/frames/pdo.hpp"
#include "can_frames/frames/sync.hpp"
#include "can_frames/log/log_line.hpp"
#include "tools/testing/test_dir.hpp"

namespace zenith::bench::replay::test {

inline constexpr std::int64_t kLogStartNs = 1'700'000'000'000'000'000;  // CLOCK_REALTIME-like
inline constexpr std::int64_t kCycleNs = 10'000'000;

/// A fresh folder named after the running test.
inline std::filesystem::path test_dir() {
  return zenith::testing::fresh_test_dir("zenith_bench_replay");
}

/// A log's frames in memory, for the tests to index.
inline std::vector<LoggedFrame> frames_of(const RecordedLog& log) {
  return {log.frames.begin(), log.frames.end()};
}

/// The text of a log, line by line.
struct LogText {
  std::string text;

  void frame(std::int64_t t_ns, const can::CanFrame& f, std::string_view iface = "zenith0") {
    text += can::format_log_line(t_ns, iface, f) + "\n";
  }
  void line(std::string_view raw) { (text += raw) += "\n"; }

  std::filesystem::path write(const std::filesystem::path& path) const {
    std::ofstream(path) << text;
    return path;
  }
};

/// The controller's target for drive `leg` in cycle k of the synthetic run.
inline std::int32_t target_of(std::int64_t k, int leg) {
  return static_cast<std::int32_t>(1000 * k + 100 * leg);
}

/// One cycle of a synthetic run at kLogStartNs + offset_ns + k·10 ms: SYNC, the drives' and
/// encoders' TPDOs (plant), then the three RPDO1s (controller), in time order as a bus logs
/// them. `target_delta` is added to drive `delta_leg`'s target.
inline void add_cycle(LogText& log, std::int64_t k, std::int64_t offset_ns = 0, int delta_leg = 0,
                      std::int32_t target_delta = 0) {
  const std::int64_t t = kLogStartNs + offset_ns + k * kCycleNs;
  log.frame(t, can::encode(can::Sync{static_cast<std::uint8_t>(k % 240 + 1)}));
  for (int leg = 1; leg <= 3; ++leg) {
    log.frame(t + 200'000 + leg * 1000,
              can::encode(
                  can::DriveStatus{static_cast<std::uint8_t>(leg), 0x0237, target_of(k - 1, leg)}));
  }
  for (int leg = 1; leg <= 3; ++leg) {
    log.frame(t + 300'000 + leg * 1000,
              can::encode(can::DriveVelocity{static_cast<std::uint8_t>(leg), 100, 2}));
  }
  for (int leg = 1; leg <= 3; ++leg) {
    log.frame(t + 400'000 + leg * 1000,
              can::encode(can::EncoderPosition{static_cast<std::uint8_t>(0x10 + leg),
                                               static_cast<std::uint32_t>(k * 10 + leg)}));
  }
  for (int leg = 1; leg <= 3; ++leg) {
    const std::int32_t delta = leg == delta_leg ? target_delta : 0;
    log.frame(t + 2'000'000 + leg * 1000,
              can::encode(can::DriveCommand{static_cast<std::uint8_t>(leg), 0x000F,
                                            target_of(k, leg) + delta}));
  }
}

/// A whole run: NMT start, then `cycles` cycles.
inline LogText synthetic_run(std::int64_t cycles, std::int64_t changed_cycle = -1,
                             int delta_leg = 0, std::int32_t target_delta = 0) {
  LogText log;
  log.frame(kLogStartNs - 5'000'000, can::encode(can::NmtFrame{can::NmtCommand::kStart, 0}));
  for (std::int64_t k = 0; k < cycles; ++k) {
    if (k == changed_cycle) {
      add_cycle(log, k, 0, delta_leg, target_delta);
    } else {
      add_cycle(log, k);
    }
  }
  return log;
}

/// `n` cycles as controller_cycles would find them in synthetic_run, starting at `start_ns`.
inline std::vector<ControllerCycle> cycles(std::size_t n, std::int64_t start_ns = 5'000'000) {
  std::vector<ControllerCycle> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::int64_t>(i);
    out[i].sync_ns = start_ns + k * kCycleNs;
    out[i].sync_counter_or_none = static_cast<std::uint8_t>(k % 240 + 1);
    for (int leg = 1; leg <= 3; ++leg) {
      out[i].drives[static_cast<std::size_t>(leg - 1)] =
          DriveOutput{0x000F, target_of(k, leg), out[i].sync_ns + 2'000'000 + leg * 1000};
    }
  }
  return out;
}

}  // namespace zenith::bench::replay::test
