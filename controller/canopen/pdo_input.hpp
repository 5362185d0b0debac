// Process data in: encoder TPDO1 (position value) and drive TPDO1 (statusword, position actual)
// and TPDO2 (velocity actual, following error) into fixed latest-sample slots, each with its
// receive timestamp, a sample counter and the number of cycles it has been missing. Frames of the
// wrong length, for nodes not in the map, or for PDOs the nodes do not have are counted by kind,
// never dropped unseen.
#pragma once

#include <array>
#include <cstdint>

#include "can_frames/bus/can_frame.hpp"
#include "controller/canopen/events.hpp"
#include "controller/canopen/node_slots.hpp"

namespace zenith::ctl::canopen {

struct SampleClock {
  std::int64_t t_ns = 0;             ///< receive timestamp of the latest sample
  std::uint64_t count = 0;           ///< samples since reset; 0: none yet
  std::uint32_t missing_cycles = 0;  ///< cycles in a row that ended without a new sample
  std::uint32_t in_last_cycle = 0;   ///< samples that arrived during the last cycle
  bool missing_reported = false;     ///< kPdoMissing sent and no sample since
  std::uint64_t count_at_cycle = 0;  ///< count when the last cycle ended
};

struct EncoderSample {
  std::uint32_t position_counts = 0;  ///< 0x6004
  SampleClock clock;
};

struct DriveStatusSample {
  std::uint16_t statusword = 0;         ///< 0x6041
  std::int32_t position_actual_pu = 0;  ///< 0x6064
  SampleClock clock;
};

struct DriveVelocitySample {
  std::int32_t velocity_actual_pu_s = 0;  ///< 0x606C
  std::int32_t following_error_pu = 0;    ///< 0x60F4
  SampleClock clock;
};

enum class PdoVerdict : std::uint8_t {
  kNotPdo,  ///< not a TPDO function code (0x180, 0x280, 0x380, 0x480)
  kAccepted,
  kWrongLength,  ///< a PDO of one of our nodes with another length than its mapping
  kUnknownNode,  ///< a TPDO of a node not in the map
  kUnmapped,     ///< a TPDO our node does not send (encoder TPDO2, any TPDO3/4)
  kRemote,       ///< RTR, extended or error frame on a TPDO id
};

struct PdoCounters {
  std::uint64_t accepted = 0;
  std::uint64_t wrong_length = 0;
  std::uint64_t unknown_node = 0;
  std::uint64_t unmapped = 0;
  std::uint64_t remote = 0;
  std::uint64_t out_of_order = 0;  ///< accepted with a timestamp older than the previous sample
};

class PdoInput {
 public:
  PdoInput(const NodeSlots& slots, EventLog& events, std::uint32_t missing_limit_cycles) noexcept;

  void reset() noexcept;
  PdoVerdict on_frame(const can::TimedFrame& frame) noexcept;
  /// Closes a cycle: missing counts, and (when expect_samples) kPdoMissing once a node has been
  /// missing for the limit, kPdoResumed when it is back.
  void end_cycle(std::int64_t now_ns, bool expect_samples) noexcept;

  const EncoderSample& encoder(int leg_index) const noexcept {
    return encoders_[static_cast<unsigned>(leg_index)];
  }
  const DriveStatusSample& drive_status(int leg_index) const noexcept {
    return status_[static_cast<unsigned>(leg_index)];
  }
  const DriveVelocitySample& drive_velocity(int leg_index) const noexcept {
    return velocity_[static_cast<unsigned>(leg_index)];
  }
  const PdoCounters& counters() const noexcept { return counters_; }

 private:
  void stamp(SampleClock& clock, std::int64_t t_ns) noexcept;
  void close(SampleClock& clock, std::uint8_t node, std::int64_t now_ns, bool expect) noexcept;

  const NodeSlots& slots_;
  EventLog& events_;
  std::uint32_t missing_limit_;
  std::array<EncoderSample, kEncoderCount> encoders_{};
  std::array<DriveStatusSample, kDriveCount> status_{};
  std::array<DriveVelocitySample, kDriveCount> velocity_{};
  PdoCounters counters_;
};

}  // namespace zenith::ctl::canopen
