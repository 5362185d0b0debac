// EMCY consumer (CiA 301): the latest emergency of each node, whether an error is active, and
// the error reset (code 0x0000) that clears it.
#pragma once

#include <array>
#include <cstdint>

#include "can_frames/frames/emcy.hpp"
#include "controller/canopen/events.hpp"
#include "controller/canopen/node_slots.hpp"

namespace zenith::ctl::canopen {

struct EmcyStatus {
  bool error_active = false;        ///< an error EMCY came and no error reset since
  std::uint16_t error_code = 0;     ///< of the latest EMCY (0x0000 after an error reset)
  std::uint16_t last_error = 0;     ///< the latest non-zero error code
  std::uint8_t error_register = 0;  ///< 0x1001 as the latest EMCY reported it
  std::array<std::uint8_t, 5> manufacturer_data{};
  std::int64_t t_ns = 0;  ///< latest EMCY
  std::uint64_t errors = 0;
  std::uint64_t resets = 0;
};

class EmcyMonitor {
 public:
  EmcyMonitor(const NodeSlots& slots, EventLog& events) noexcept;
  void reset() noexcept { status_ = {}; }
  /// A decoded EMCY of the node in slot: kEmcyError or kEmcyReset.
  void on_emcy(int slot, const can::Emergency& emcy, std::int64_t t_ns) noexcept;
  const EmcyStatus& status(int slot) const noexcept { return status_[static_cast<unsigned>(slot)]; }

 private:
  const NodeSlots& slots_;
  EventLog& events_;
  std::array<EmcyStatus, kNodeCount> status_{};
};

}  // namespace zenith::ctl::canopen
