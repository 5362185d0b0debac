// The tracking receiver as an optional node beside the drives and encoders: not in the start-up
// (the antenna moves without it), brought up on its own and watched through its TPDO1.
//
// When ReceiverLinkConfig::expected: start() sends NMT reset communication to the receiver; its
// boot-up (or a heartbeat saying pre-operational) is answered by NMT start. Its objects are left
// at their power-on values (TPDO1 on every SYNC, no heartbeat): the TPDO on every SYNC is its
// heartbeat. Each TPDO1 is decoded with the frame table's decoder into a ReceiverSample; frames
// that do not decode are counted. No TPDO for lost_timeout_ns once one has come (or after
// start) is kReceiverLost, the next one kReceiverResumed: events for the caller, never a
// node fault of the master.
#pragma once

#include <cstdint>

#include "can_frames/bus/can_frame.hpp"
#include "controller/canopen/events.hpp"
#include "controller/canopen/frame_output.hpp"

namespace zenith::ctl::canopen {

struct ReceiverLinkConfig {
  bool expected = false;  ///< false: the receiver's frames are unknown ids, as without it
  /// No TPDO for this long: the receiver is lost (the tracker falls back to program track).
  std::int64_t lost_timeout_ns = 500'000'000;
};

/// The receiver's newest TPDO1, decoded.
struct ReceiverSample {
  std::int64_t received_ns = 0;  ///< receive timestamp (bus clock); 0: none yet
  double level_dbm = 0.0;
  double cn0_dbhz = 0.0;
  bool locked = false;
  bool level_valid = false;
  bool interference = false;
  std::uint8_t counter = 0;  ///< 0x2103
  std::uint64_t count = 0;   ///< samples since start
};

struct ReceiverCounters {
  std::uint64_t tpdos = 0;       ///< decoded
  std::uint64_t bad_frames = 0;  ///< on its TPDO1 or heartbeat id but not decodable
  std::uint64_t boot_ups = 0;
  std::uint64_t losses = 0;
};

class ReceiverLink {
 public:
  /// node_id: NodeMap::receiver_node.
  ReceiverLink(const ReceiverLinkConfig& config, std::uint8_t node_id, EventLog& events) noexcept;

  bool expected() const noexcept { return config_.expected; }
  /// Whether the frame is the receiver's (TPDO1 or heartbeat) and was taken here.
  bool on_frame(const can::TimedFrame& frame, FrameOutput& out) noexcept;
  void start(std::int64_t now_ns, FrameOutput& out) noexcept;
  /// Once per cycle: the loss timeout.
  void cycle(std::int64_t now_ns) noexcept;

  const ReceiverSample& sample() const noexcept { return sample_; }
  /// TPDOs coming (none missing for lost_timeout_ns).
  bool alive() const noexcept { return alive_; }
  const ReceiverCounters& counters() const noexcept { return counters_; }

 private:
  void on_tpdo(const can::TimedFrame& frame) noexcept;
  void on_heartbeat(const can::TimedFrame& frame, FrameOutput& out) noexcept;

  ReceiverLinkConfig config_;
  std::uint8_t node_id_;
  EventLog& events_;
  ReceiverSample sample_;
  ReceiverCounters counters_;
  std::int64_t watch_from_ns_ = 0;  ///< last TPDO, or the start
  bool started_ = false;
  bool alive_ = false;
  bool lost_reported_ = false;
};

}  // namespace zenith::ctl::canopen
