// A campaign interrupted (SIGINT/SIGTERM to zenith-bench): running cases stop at their next
// step with verdict error, their processes are ended, and the summary is still written.
#pragma once

#include <atomic>
#include <stdexcept>

namespace zenith::bench {

inline std::atomic<bool>& interrupt_flag() noexcept {
  static std::atomic<bool> flag{false};
  return flag;
}
inline void request_interrupt() noexcept { interrupt_flag().store(true); }
inline bool interrupted() noexcept { return interrupt_flag().load(std::memory_order_relaxed); }

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

}  // namespace zenith::bench
