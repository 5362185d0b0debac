// zenith-acu's fault log on stderr: one line per fault as it latches (bus time, cycle, cause,
// sources, reaction), per fault reset that cleared or was refused, and per late SYNC (at most one
// line a second, with the count). The 10 ms loop only pushes records into a FaultEventRing
// (fault_events.hpp); this thread, at normal priority, formats and writes them, so that a
// terminal or a full pipe never stalls the loop.
//
//   zenith-acu: fault at 12.340000000 s (cycle 1234): foreign_rpdo (COB-ID 0x201, another node
//               on a drive's RPDO), reaction disable
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stop_token>
#include <string>
#include <thread>

#include "controller/acu/fault_events.hpp"

namespace zenith::ctl {

/// One log line for a record, without the newline.
std::string format_fault_event(const FaultEvent& event);

class FaultLog {
 public:
  enum class Mode : std::uint8_t {
    kThread,  ///< a thread drains the ring every kPollMs (production)
    kManual,  ///< the owner calls drain() (tests)
  };
  static constexpr int kPollMs = 10;

  /// Writes to `out` (stderr in zenith-acu); the ring is the loop's.
  FaultLog(FaultEventRing& ring, std::FILE* out, Mode mode = Mode::kThread);
  /// stop().
  ~FaultLog();
  FaultLog(const FaultLog&) = delete;
  FaultLog& operator=(const FaultLog&) = delete;

  /// Formats and writes every queued record (and a line for records the ring refused); how many
  /// it wrote. kManual, or the destructor.
  std::size_t drain();
  /// Stops the thread and writes what is still queued (before the final summary); idempotent.
  void stop();
  std::uint64_t written() const noexcept { return written_.load(std::memory_order_relaxed); }

 private:
  void run(const std::stop_token& stop);

  FaultEventRing& ring_;
  std::FILE* out_;
  std::uint64_t lost_reported_ = 0;
  std::atomic<std::uint64_t> written_{0};
  std::jthread thread_;
};

}  // namespace zenith::ctl
