// The faults the plant can inject, what each applies to and which parameter it
// takes. One table, so that the YAML reader, the truth output and the docs agree.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace zenith::plant {

enum class FaultKind : std::uint8_t {
  kStuck,           ///< encoder repeats its last value
  kDropout,         ///< encoder silent: no position PDOs
  kNoiseBurst,      ///< encoder: extra white noise, sigma_counts
  kJump,            ///< encoder: offset_counts added
  kAddedLatency,    ///< encoder: latency_ms more between sampling and transmission
  kHeartbeatStop,   ///< encoder or drive: no heartbeats
  kDriveFault,      ///< drive: fault state with EMCY emcy_code
  kStall,           ///< drive: the motor gives at most torque_fraction of its torque
  kFollowingError,  ///< drive: the joint lags its motor by offset_deg
  kJam,             ///< leg: the lower joint locked
  kWindGust,        ///< mechanism: a gust of speed_m_s
  kBusDrop,         ///< bus: frames of the node dropped
  kBusDelay,        ///< bus: frames of the node delayed by delay_ms
  kBusCorrupt,      ///< bus: data byte 0 of the node's frames XOR xor_mask
  kRainFade,        ///< receiver: a fade of depth_db, reached over ramp_s
  kBlockage,        ///< receiver: depth_db off level and C/N0 at once
  kInterference,    ///< receiver: a second carrier at level_db relative to the beacon
  kReceiverUnlock,  ///< receiver: out of lock
};
inline constexpr std::size_t kFaultKindCount = 18;

enum class TargetType : std::uint8_t { kEncoder, kDrive, kLeg, kMechanism, kReceiver };

struct FaultTarget {
  TargetType type = TargetType::kMechanism;
  std::uint8_t index = 0;  ///< 0..2 for encoders, drives and legs
  bool operator==(const FaultTarget&) const = default;
};

struct FaultKindInfo {
  FaultKind kind;
  std::string_view name;                          ///< the YAML `kind:` value
  bool encoder, drive, leg, mechanism, receiver;  ///< which targets it accepts
  std::string_view parameter;                     ///< its parameter field, empty if none
  bool parameter_required;
  double parameter_default;
  double parameter_min, parameter_max;
  std::string_view description;
};

// clang-format off
inline constexpr std::array<FaultKindInfo, kFaultKindCount> kFaultKinds{{
  {FaultKind::kStuck, "stuck", true, false, false, false, false, "", false, 0, 0, 0,
   "the encoder keeps sending its last value"},
  {FaultKind::kDropout, "dropout", true, false, false, false, false, "", false, 0, 0, 0,
   "the encoder sends no position frames (heartbeats continue)"},
  {FaultKind::kNoiseBurst, "noise_burst", true, false, false, false, false, "sigma_counts", true, 0,
   0.01, 1e6, "extra white noise on the encoder reading, in counts (1 sigma)"},
  {FaultKind::kJump, "jump", true, false, false, false, false, "offset_counts", true, 0, -1e6, 1e6,
   "a step added to the encoder reading, in counts"},
  {FaultKind::kAddedLatency, "added_latency", true, false, false, false, false, "latency_ms", true, 0,
   0.001, 1000, "more time between sampling and transmission"},
  {FaultKind::kHeartbeatStop, "heartbeat_stop", true, true, false, false, false, "", false, 0, 0, 0,
   "the node stops producing heartbeats (everything else continues)"},
  {FaultKind::kDriveFault, "drive_fault", false, true, false, false, false, "emcy_code", false, 0x2310,
   0x1000, 0xFFFF, "the drive enters Fault and sends EMCY with this code"},
  {FaultKind::kStall, "stall", false, true, false, false, false, "torque_fraction", false, 0, 0, 1,
   "the motor produces at most this fraction of its peak torque"},
  {FaultKind::kFollowingError, "following_error", false, true, false, false, false, "offset_deg", true,
   0, -30, 30, "the joint lags the drive's own position by this angle (a slipping coupling)"},
  {FaultKind::kJam, "jam", false, false, true, false, false, "", false, 0, 0, 0,
   "the leg's lower joint is locked mechanically"},
  {FaultKind::kWindGust, "wind_gust", false, false, false, true, false, "speed_m_s", true, 0, 0.1, 80,
   "a gust of this speed on top of the mean wind"},
  {FaultKind::kBusDrop, "bus_drop", true, true, false, false, false, "", false, 0, 0, 0,
   "the built-in bus drops every frame of the node (its id & 0x7F)"},
  {FaultKind::kBusDelay, "bus_delay", true, true, false, false, false, "delay_ms", true, 0, 0.001, 1000,
   "the built-in bus delays the node's frames"},
  {FaultKind::kBusCorrupt, "bus_corrupt", true, true, false, false, false, "xor_mask", false, 1, 1,
   255, "the built-in bus XORs data byte 0 of the node's frames with this mask"},
  {FaultKind::kRainFade, "rain_fade", false, false, false, false, true, "depth_db", true, 0, 0,
   60, "rain: level and C/N0 drop by depth_db (plus the sky noise), reached linearly over ramp_s"},
  {FaultKind::kBlockage, "blockage", false, false, false, false, true, "depth_db", true, 0, 0,
   100, "something in the beam: level and C/N0 drop by depth_db at once"},
  {FaultKind::kInterference, "interference", false, false, false, false, true, "level_db", true,
   0, -60, 30, "a second carrier in band at level_db relative to the clear-sky beacon"},
  {FaultKind::kReceiverUnlock, "receiver_unlock", false, false, false, false, true, "", false, 0,
   0, 0, "the receiver loses lock; at the end it reacquires as after any loss"},
}};

/// A kind's second, optional parameter (only rain_fade's ramp).
struct FaultSecondParameter {
  FaultKind kind;
  std::string_view name;
  double default_value, min, max;
  std::string_view description;
};
inline constexpr std::array<FaultSecondParameter, 1> kFaultSecondParameters{{
  {FaultKind::kRainFade, "ramp_s", 0, 0, 3600, "the time the fade takes to reach depth_db (0: a step)"},
}};
// clang-format on

constexpr const FaultKindInfo& info(FaultKind kind) noexcept {
  return kFaultKinds[static_cast<std::size_t>(kind)];
}
constexpr std::string_view to_string(FaultKind kind) noexcept { return info(kind).name; }
/// The kind's second parameter, nullptr if it has none.
constexpr const FaultSecondParameter* second_parameter(FaultKind kind) noexcept {
  for (const auto& p : kFaultSecondParameters) {
    if (p.kind == kind) return &p;
  }
  return nullptr;
}
std::optional<FaultKind> fault_kind_from_string(std::string_view name) noexcept;

/// "encoder_1", "drive_3", "leg_2", "mechanism", "receiver".
std::string to_string(const FaultTarget& target);
std::optional<FaultTarget> fault_target_from_string(std::string_view name) noexcept;
bool accepts(const FaultKindInfo& kind, const FaultTarget& target) noexcept;

}  // namespace zenith::plant
