// A tracking receiver (beacon receiver) as a CANopen device: level, C/N0, lock status and a
// measurement counter in manufacturer-specific objects 0x2100..0x2103, sent in TPDO1 on every
// n-th SYNC (transmission type n = 1..240). Averaging time 0x2110 and lock threshold 0x2111 are
// writable; the plant's RF model reads them through the accessors. No CiA device profile covers
// such receivers. See docs/plant-canopen.md.
#pragma once

#include <cstdint>

#include "can_frames/frames/pdo.hpp"
#include "plant/canopen/receiver_source.hpp"
#include "plant/canopen/slave_node.hpp"

namespace zenith::plant::canopen {

/// 0x1000: no standard device profile (CiA 301: profile number 0).
inline constexpr std::uint32_t kReceiverDeviceType = 0;
/// "RCV" in ASCII, as the vendor id spells "ZENI".
inline constexpr std::uint32_t kReceiverProductCode = 0x00524356;

inline constexpr std::uint16_t kMinAveragingTimeMs = 1;
inline constexpr std::uint16_t kMaxAveragingTimeMs = 1000;

struct ReceiverConfig {
  std::uint8_t node_id = 0x21;
  NodeIdentity identity{kZenithVendorId, kReceiverProductCode, 0x00010000, 0};
  std::uint16_t heartbeat_ms = 0;
  double clock_drift_ppm = 0.0;
  std::uint16_t averaging_time_ms = 100;           ///< 0x2110 power-on value, 1..1000
  std::uint16_t lock_threshold_centi_dbhz = 3500;  ///< 0x2111 power-on value, 0.01 dB-Hz
  std::uint8_t transmission_type = 1;              ///< 0x1800:02 power-on value, 1..240
};

class ReceiverNode final : public SlaveNode {
 public:
  /// Throws std::invalid_argument for a bad configuration (node id, averaging time, type).
  ReceiverNode(const ReceiverConfig& config, ReceiverSource& source);

  /// 0x2110 and 0x2111 as they are now: what the RF model averages over and locks at.
  std::uint16_t averaging_time_ms() const noexcept;
  std::uint16_t lock_threshold_centi_dbhz() const noexcept;
  double lock_threshold_dbhz() const noexcept { return 0.01 * lock_threshold_centi_dbhz(); }

  /// Readings whose level or C/N0 lay outside what the objects hold, reported saturated (TPDO
  /// measurements and SDO reads alike); never reset.
  std::uint64_t saturated_readings() const noexcept { return saturated_readings_; }

 private:
  void on_nmt_transition(can::NmtState from, can::NmtState to, std::int64_t now_ns,
                         FrameSink& out) noexcept override;
  void on_reset_communication(std::int64_t now_ns) noexcept override;
  void on_sync(const can::TimedFrame& sync, FrameSink& out) noexcept override;
  void after_write(const ObjectEntry& entry, std::int64_t now_ns, FrameSink& out) noexcept override;
  void before_read(ObjectEntry& entry, std::int64_t now_ns) noexcept override;

  /// The source's reading at t_ns in the objects' units (counter 0), counting saturation.
  can::ReceiverLevel measure(std::int64_t t_ns) noexcept;
  void transmit(std::int64_t transmit_ns, FrameSink& out) noexcept;

  ReceiverSource& source_;
  PdoParameters tpdo1_;
  EntryHandle level_;
  EntryHandle cn0_;
  EntryHandle status_;
  EntryHandle counter_;
  EntryHandle averaging_time_ms_;
  EntryHandle lock_threshold_;
  unsigned syncs_since_transmit_ = 0;
  std::uint64_t saturated_readings_ = 0;
};

}  // namespace zenith::plant::canopen
