// What a case may ask of `zenith-bench run`, checked when the case loads so that `validate`
// refuses what `run` cannot do. Each bound follows from what a run does (docs/test-cases.md,
// "Bounds", has the table and the arithmetic).
#pragma once

#include <cstddef>

namespace zenith::bench {

/// The timing metrics leave out the first second (start-up: the controller configures its
/// nodes and touches its memory once); a case needs at least one second more to judge them.
inline constexpr double kMinCaseDurationS = 2.0;

/// What a run reserves for its recording per second of case (bench/run/case_session.cpp):
/// about 13 frames per 10 ms cycle (more with bus load), and telemetry and truth at 100 Hz.
inline constexpr std::size_t kFramesPerSecondReserved = 1400;
inline constexpr std::size_t kSamplesPerSecondReserved = 105;

/// A run reserves its recording up front: per second of case 1400 bus frames of 32 bytes and
/// 105 telemetry and truth samples each (sizes in docs/test-cases.md, "Bounds"), 1.15 GB at two
/// hours. The budget is 2 GiB per case: the other half is room for what grows with the case
/// (the samples as the interface gains fields, the metrics' own arrays).
inline constexpr double kMaxCaseDurationS = 7200.0;
inline constexpr std::size_t kRecordingBudgetBytes = std::size_t{2} << 30;

/// A virtual-time case that keeps no bus frames and at most one sample per kMinLongCaseEveryS
/// (`record:`, case_record.hpp) may last a day: 11 samples a second reserved for 86 400 s are
/// fewer than 105 for two hours. Every other time of a case (a step, a dwell, a fault's length,
/// a row's time) is bounded by it too, so that no instant comes near the 9.2e9 s where
/// nanoseconds overflow an int64, not even a table's 100 000 rows summed (8.64e9 s).
inline constexpr double kMaxLongCaseDurationS = 86'400.0;
inline constexpr double kMinLongCaseEveryS = 0.2;

/// Rows of a trajectory table the case gives itself (an ephemeris's rows, a points list): the
/// controller's default max_track_points (docs/acu-config.md). A longer table the controller
/// would refuse; its one command is 24 bytes a row.
inline constexpr std::size_t kMaxTableRows = 100'000;

/// Bus faults: each is a rule of the built-in bus, which has 256 rule slots
/// (can_frames/sim/shared_timeline.hpp, kMaxFaultRules).
inline constexpr std::size_t kMaxBusFaults = 256;

/// A case file is read whole: 16 MiB is some 300 000 lines, far more than a case of
/// kMaxTableRows points needs.
inline constexpr std::size_t kMaxCaseFileBytes = std::size_t{16} << 20;

/// An ephemeris CSV line: a row is three numbers, some 60 characters.
inline constexpr std::size_t kMaxCsvLineBytes = 1024;

/// What an error message echoes of its input: at most this many characters of a value.
inline constexpr std::size_t kMaxEchoChars = 120;

}  // namespace zenith::bench
