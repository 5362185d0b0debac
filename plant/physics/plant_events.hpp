// Events of the plant's physics, recorded with their time in a small fixed-capacity queue that
// the plant's owner drains (and publishes). Recorded on transitions only, so that a mechanism
// stuck at a singularity produces one solver_failed event (and one solver_recovered when it is
// back), not one per retry.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "plant/kinematics/forward_solver.hpp"

namespace zenith::plant {

enum class PlantEventKind : std::uint8_t {
  solver_failed,     ///< the forward solve gave `status` != ok: the pose is held at the last good
  solver_recovered,  ///< the forward solve is ok again
  hard_stop_hit,     ///< leg's joint met an end stop (value: alpha, rad)
  hard_stop_left,    ///< leg's joint left the end stop (value: alpha, rad)
};

const char* to_string(PlantEventKind kind) noexcept;

struct PlantEvent {
  std::int64_t time_ns = 0;
  PlantEventKind kind = PlantEventKind::solver_failed;
  int leg = -1;                          ///< 0..2 for joint events, -1 for the mechanism
  SolveStatus status = SolveStatus::ok;  ///< solver events: the solve's status
  double value = 0.0;  ///< solver events: rcond of the attempt; stop events: alpha, rad
};

/// Ring of events; when full the newest is dropped and counted (the oldest tell how it began).
class EventQueue {
 public:
  static constexpr std::size_t kCapacity = 64;

  void push(const PlantEvent& event) noexcept;
  /// Oldest first; false when empty.
  bool pop(PlantEvent& event) noexcept;
  std::size_t size() const noexcept { return size_; }
  std::uint64_t dropped() const noexcept { return dropped_; }
  std::uint64_t recorded() const noexcept { return recorded_; }

 private:
  std::array<PlantEvent, kCapacity> ring_{};
  std::size_t head_ = 0;  // oldest
  std::size_t size_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t recorded_ = 0;
};

}  // namespace zenith::plant
