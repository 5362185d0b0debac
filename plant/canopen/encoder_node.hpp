// A CiA 406 single-turn absolute rotary encoder (the upper joints β): position value 0x6004 in
// TPDO1, sent cyclically on the encoder's own drifting clock (transmission type 254/255, period
// 0x6200) or every n-th SYNC (type n = 1..240). See docs/plant-canopen.md.
#pragma once

#include <cstdint>

#include "plant/canopen/encoder_source.hpp"
#include "plant/canopen/slave_node.hpp"

namespace zenith::plant::canopen {

/// 0x1000: profile 406, additional information 1 = single-turn absolute rotary encoder.
inline constexpr std::uint32_t kEncoderDeviceType = 0x00010196;

struct EncoderConfig {
  std::uint8_t node_id = 0x11;
  NodeIdentity identity{kZenithVendorId, 406, 0x00010000, 0};
  std::uint16_t heartbeat_ms = 0;
  double clock_drift_ppm = 0.0;  ///< positive: the encoder's 10 ms last longer on the bus clock
  /// 0x6501, what EncoderSource returns: counts per revolution of the sensor itself.
  std::uint32_t physical_counts_per_rev = 1u << 16;
  /// 0x6001 power-on value; writable 1 .. physical_counts_per_rev.
  std::uint32_t counts_per_rev = 1u << 16;
  std::uint16_t cyclic_timer_ms = 10;    ///< 0x6200 (= 0x1800:05) power-on value; 0: none
  std::uint8_t transmission_type = 254;  ///< 0x1800:02 power-on value
};

class EncoderNode final : public SlaveNode {
 public:
  /// Throws std::invalid_argument for a bad configuration (node id, resolutions, type).
  EncoderNode(const EncoderConfig& config, EncoderSource& source);

  /// 0x6001 and 0x6002 as they are now.
  std::uint32_t measuring_units_per_rev() const noexcept;
  std::uint32_t total_measuring_range() const noexcept;
  /// The position value for a physical count, with the present scaling.
  std::uint32_t scale(std::uint32_t physical_counts) const noexcept;

 private:
  void on_nmt_transition(can::NmtState from, can::NmtState to, std::int64_t now_ns,
                         FrameSink& out) noexcept override;
  void on_reset_application(std::int64_t now_ns) noexcept override;
  void on_reset_communication(std::int64_t now_ns) noexcept override;
  void on_power_off() noexcept override;
  void on_sync(const can::TimedFrame& sync, FrameSink& out) noexcept override;
  std::int64_t next_profile_deadline_ns() const noexcept override;
  void run_profile_deadline(std::int64_t due_ns, FrameSink& out) noexcept override;
  std::uint32_t check_write(const ObjectEntry& entry, std::uint32_t value) noexcept override;
  void after_write(const ObjectEntry& entry, std::int64_t now_ns, FrameSink& out) noexcept override;
  void before_read(ObjectEntry& entry, std::int64_t now_ns) noexcept override;
  bool transmission_type_supported(std::uint16_t comm_index,
                                   std::uint8_t type) const noexcept override;

  bool cyclic() const noexcept;
  /// Restarts the cyclic timer and the SYNC count at now_ns (entering operational, new timing).
  void restart_transmission(std::int64_t now_ns) noexcept;
  void transmit(std::int64_t transmit_ns, FrameSink& out) noexcept;

  EncoderSource& source_;
  std::uint32_t physical_counts_per_rev_;
  PdoParameters tpdo1_;
  EntryHandle units_per_rev_;
  EntryHandle total_range_;
  EntryHandle position_;
  EntryHandle cyclic_timer_ms_;
  PeriodicTimer cyclic_timer_;
  unsigned syncs_since_transmit_ = 0;
};

}  // namespace zenith::plant::canopen
