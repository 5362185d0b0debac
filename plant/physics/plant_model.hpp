// One complete emulated plant from its parameters: the ideal-mount switch (ideal_mount.hpp), the
// assembly draw (geometry errors and zero offsets from the seed), the site draw (heading and
// levelling errors), the physics, the three upper encoders reading the physics' beta history, and
// the true site frame. This is what the CANopen nodes are wired to:
//   drive node i:   physics().set_demand(i, ...) on RPDO / SYNC, physics().feedback(i) for TPDOs
//   encoder node i: encoder(i).position_counts(t) at each transmission (after advance_to(t))
//   fault timeline: physics().set_drive_faults(i, ...), set_wind_gust(...),
//                   encoder(i).set_faults(...)
#pragma once

#include <array>

#include "plant/kinematics/geometry_file.hpp"
#include "plant/kinematics/site_frame.hpp"
#include "plant/physics/assembly_draw.hpp"
#include "plant/physics/plant_params.hpp"
#include "plant/physics/plant_physics.hpp"
#include "plant/physics/site_draw.hpp"
#include "plant/sensors/upper_encoder.hpp"

namespace zenith::plant {

class PlantModel {
 public:
  /// geometry: the explicit part of the mechanism (nominal dimensions + explicit errors, e.g. the
  /// plant config's `geometry:` section); the draw is added to it. Throws std::invalid_argument.
  explicit PlantModel(const PlantParams& params, const GeometryConfig& geometry = {});
  PlantModel(const PlantModel&) = delete;
  PlantModel& operator=(const PlantModel&) = delete;

  PlantPhysics& physics() noexcept { return physics_; }
  const PlantPhysics& physics() const noexcept { return physics_; }
  UpperEncoder& encoder(int leg) noexcept { return encoders_[index(leg)]; }
  const UpperEncoder& encoder(int leg) const noexcept { return encoders_[index(leg)]; }

  /// The parameters in use: the given ones after apply_ideal_mount(), with the drawn zero offsets
  /// added.
  const PlantParams& params() const noexcept { return params_; }
  const AssemblyDraw& draw() const noexcept { return draw_; }
  const SiteDraw& site_draw() const noexcept { return site_draw_; }
  /// Where the mount truly stands: the `site:` values plus the site draw.
  const SiteFrame& site() const noexcept { return site_; }

 private:
  static std::size_t index(int leg) noexcept {
    return static_cast<std::size_t>(leg < 0 ? 0 : (leg > 2 ? 2 : leg));
  }

  PlantParams built_;  // the given params after apply_ideal_mount()
  AssemblyDraw draw_;
  SiteDraw site_draw_;
  SiteFrame site_;
  PlantParams params_;
  PlantPhysics physics_;
  std::array<UpperEncoder, 3> encoders_;
};

}  // namespace zenith::plant
