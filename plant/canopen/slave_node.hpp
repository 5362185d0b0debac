// The CiA 301 part every plant slave shares: NMT state machine, boot-up and heartbeat producer,
// SDO server, EMCY producer, the communication objects (0x1000..0x1FFF) and the fault-timeline
// hooks. EncoderNode and DriveNode add their device profiles. Pure logic: frames come in through
// on_frame, time through advance, frames go out through a FrameSink; no call after construction
// allocates or throws.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/frames/canopen_values.hpp"
#include "plant/canopen/error_state.hpp"
#include "plant/canopen/frame_sink.hpp"
#include "plant/canopen/local_clock.hpp"
#include "plant/canopen/object_dictionary.hpp"
#include "plant/canopen/sdo_server.hpp"

namespace zenith::plant::canopen {

/// Not a CiA-assigned vendor id: "ZENI" in ASCII, so a log shows an emulated node at once.
inline constexpr std::uint32_t kZenithVendorId = 0x5A454E49;

/// 0x1018 identity object.
struct NodeIdentity {
  std::uint32_t vendor_id = kZenithVendorId;
  std::uint32_t product_code = 0;
  std::uint32_t revision_number = 0x00010000;
  std::uint32_t serial_number = 0;
};

struct SlaveConfig {
  std::uint8_t node_id = 1;
  std::uint32_t device_type = 0;   ///< 0x1000
  NodeIdentity identity;           ///< 0x1018
  std::uint16_t heartbeat_ms = 0;  ///< 0x1017 power-on value; 0: no heartbeat
  double clock_drift_ppm = 0.0;    ///< the node's oscillator against the bus clock
};

/// The CiA 301 part of a device's configuration (EncoderConfig, DriveConfig, ReceiverConfig).
template <class DeviceConfig>
SlaveConfig slave_config_of(const DeviceConfig& c, std::uint32_t device_type) {
  SlaveConfig s;
  s.node_id = c.node_id;
  s.device_type = device_type;
  s.identity = c.identity;
  s.heartbeat_ms = c.heartbeat_ms;
  s.clock_drift_ppm = c.clock_drift_ppm;
  return s;
}

/// Handles of one PDO's communication parameters (0x1400+n / 0x1800+n).
struct PdoParameters {
  EntryHandle cob_id;
  EntryHandle transmission_type;
  EntryHandle event_timer_ms;
};

/// COB-ID bit 31: the PDO does not exist (disabled); bit 30 (TPDO): no RTR allowed.
inline constexpr std::uint32_t kCobIdInvalid = 0x80000000u;
inline constexpr std::uint32_t kCobIdNoRtr = 0x40000000u;

class SlaveNode : protected ObjectAccess {
 public:
  explicit SlaveNode(const SlaveConfig& config);
  ~SlaveNode() override = default;
  SlaveNode(const SlaveNode&) = delete;
  SlaveNode& operator=(const SlaveNode&) = delete;

  /// Every frame on the bus. Deadlines strictly before the frame's timestamp run first (so events
  /// stay in time order even when advance was not called in time); frames not for this node,
  /// remote requests, extended, error and invalid frames are ignored. Nothing happens before
  /// power_on.
  void on_frame(const can::TimedFrame& frame, FrameSink& out) noexcept;
  /// Runs everything due at or before now_ns in time order (heartbeats, timers, cyclic PDOs).
  void advance(std::int64_t now_ns, FrameSink& out) noexcept;
  /// When advance must be called next; kNever (INT64_MAX) when nothing is scheduled.
  std::int64_t next_deadline_ns() const noexcept;

  /// Boot: all objects to power-on values, the boot-up message, pre-operational.
  void power_on(std::int64_t now_ns, FrameSink& out) noexcept;
  /// The node goes silent and deaf until the next power_on.
  void power_off() noexcept;
  bool powered() const noexcept { return powered_; }

  /// kPreOperational, kOperational or kStopped; kBootUp while powered off.
  can::NmtState nmt_state() const noexcept { return state_; }
  std::uint8_t node_id() const noexcept { return node_id_; }
  std::uint8_t error_register() const noexcept { return errors_.error_register(); }
  const ErrorState& errors() const noexcept { return errors_; }
  const ObjectDictionary& object_dictionary() const noexcept { return od_; }
  const LocalClock& local_clock() const noexcept { return clock_; }

  // Fault-timeline hooks. The timers keep running while a hook mutes a frame kind, so frames
  // come back on their old schedule.
  /// No heartbeats (the boot-up message still goes out on a reset).
  void set_heartbeat_stopped(bool stopped) noexcept { heartbeat_stopped_ = stopped; }
  bool heartbeat_stopped() const noexcept { return heartbeat_stopped_; }
  /// No TPDOs (a dropout); everything else carries on.
  void set_pdo_silent(bool silent) noexcept { pdo_silent_ = silent; }
  bool pdo_silent() const noexcept { return pdo_silent_; }
  /// A device error with its EMCY (when the NMT state allows EMCY); clear_error sends the error
  /// reset EMCY when it was the last active one.
  void raise_error(std::uint16_t error_code, std::int64_t now_ns, FrameSink& out,
                   const std::array<std::uint8_t, 5>& manufacturer_data = {}) noexcept;
  void clear_error(std::uint16_t error_code, std::int64_t now_ns, FrameSink& out) noexcept;

 protected:
  ObjectDictionary& od() noexcept { return od_; }
  bool operational() const noexcept { return state_ == can::NmtState::kOperational; }
  /// Sends a TPDO unless the node is not operational, the PDO is disabled or muted.
  void emit_tpdo(const PdoParameters& pdo, const can::CanFrame& frame, std::int64_t due_ns,
                 FrameSink& out) noexcept;
  bool pdo_enabled(const PdoParameters& pdo) const noexcept {
    return (od_.get(pdo.cob_id) & kCobIdInvalid) == 0;
  }
  void clear_all_errors(std::int64_t now_ns, FrameSink& out) noexcept;
  /// For a TPDO sent on SYNC (transmission type n = 1..240), at a SYNC: true on every n-th one
  /// in operational, counting in `syncs_since_transmit` (which the profile resets).
  bool sync_transmission_due(const PdoParameters& pdo,
                             unsigned& syncs_since_transmit) const noexcept;

  // Building the dictionary (constructors only).
  PdoParameters add_tpdo(int number, std::uint8_t transmission_type, std::uint16_t event_timer_ms,
                         std::initializer_list<std::uint32_t> mapping);
  PdoParameters add_rpdo(int number, std::uint8_t transmission_type, std::uint16_t event_timer_ms,
                         std::initializer_list<std::uint32_t> mapping);

  // What a device profile adds. The base calls these; all have empty defaults.
  /// After an NMT transition (not the ones inside a reset).
  virtual void on_nmt_transition(can::NmtState from, can::NmtState to, std::int64_t now_ns,
                                 FrameSink& out) noexcept;
  /// Reset node and power on: the profile area is back at power-on values; reset the device.
  virtual void on_reset_application(std::int64_t now_ns) noexcept;
  /// Every reset: the communication area is back at power-on values.
  virtual void on_reset_communication(std::int64_t now_ns) noexcept;
  /// power_off: the device is dead (power stage off).
  virtual void on_power_off() noexcept;
  /// A SYNC in pre-operational or operational.
  virtual void on_sync(const can::TimedFrame& sync, FrameSink& out) noexcept;
  /// Any other frame (RPDOs); the profile checks the NMT state itself.
  virtual void on_other_frame(const can::TimedFrame& frame, FrameSink& out) noexcept;
  /// The profile's next timer instant, and running it (it must move past due_ns).
  virtual std::int64_t next_profile_deadline_ns() const noexcept;
  virtual void run_profile_deadline(std::int64_t due_ns, FrameSink& out) noexcept;

  // ObjectAccess for the communication area; profiles override and call these for what is not
  // theirs.
  std::uint32_t check_write(const ObjectEntry& entry, std::uint32_t value) noexcept override;
  void after_write(const ObjectEntry& entry, std::int64_t now_ns, FrameSink& out) noexcept override;
  void before_read(ObjectEntry& entry, std::int64_t now_ns) noexcept override;
  /// Whether a PDO (communication index 0x14xx / 0x18xx) supports a transmission type.
  virtual bool transmission_type_supported(std::uint16_t comm_index,
                                           std::uint8_t type) const noexcept;

 private:
  void run_due(std::int64_t limit_ns, bool inclusive, FrameSink& out) noexcept;
  void handle_nmt(const can::TimedFrame& frame, FrameSink& out) noexcept;
  void reset(bool application, std::int64_t now_ns, FrameSink& out) noexcept;
  void enter(can::NmtState to, std::int64_t now_ns, FrameSink& out) noexcept;
  void restart_heartbeat(std::int64_t now_ns) noexcept;
  void emit_emcy(std::uint16_t error_code, const std::array<std::uint8_t, 5>& manufacturer_data,
                 std::int64_t now_ns, FrameSink& out) noexcept;
  PdoParameters add_pdo(std::uint16_t comm_index, std::uint32_t cob_id,
                        std::uint8_t transmission_type, std::uint16_t event_timer_ms,
                        bool has_inhibit, std::initializer_list<std::uint32_t> mapping);

  std::uint8_t node_id_;
  LocalClock clock_;
  ObjectDictionary od_;
  ErrorState errors_;
  EntryHandle heartbeat_ms_;
  EntryHandle error_register_;
  PeriodicTimer heartbeat_timer_;
  can::NmtState state_ = can::NmtState::kBootUp;
  bool powered_ = false;
  bool heartbeat_stopped_ = false;
  bool pdo_silent_ = false;
};

}  // namespace zenith::plant::canopen
