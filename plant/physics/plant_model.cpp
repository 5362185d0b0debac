// Assembly draw + physics + upper encoders (see the header).
#include "plant/physics/plant_model.hpp"

#include "plant/physics/ideal_mount.hpp"

namespace zenith::plant {
namespace {

ForwardSolverConfig solver_config(const GeometryConfig& geometry) {
  ForwardSolverConfig c;
  c.platform_separation_m = geometry.platform_separation_m;
  return c;
}

}  // namespace

PlantModel::PlantModel(const PlantParams& params, const GeometryConfig& geometry)
    : built_((validate(params), apply_ideal_mount(params))),
      draw_(draw_assembly(built_)),
      site_draw_(draw_site(built_)),
      site_(true_site_alignment(built_.site, site_draw_)),
      params_(with_drawn_offsets(built_, draw_)),
      physics_(params_, assembled_geometry(geometry, draw_), solver_config(geometry)),
      encoders_{UpperEncoder(params_.sensors.upper[0], physics_.beta_history(), 0,
                             plant_stream_seed(params_, PlantStream::upper_encoder_0, 0)),
                UpperEncoder(params_.sensors.upper[1], physics_.beta_history(), 1,
                             plant_stream_seed(params_, PlantStream::upper_encoder_0, 1)),
                UpperEncoder(params_.sensors.upper[2], physics_.beta_history(), 2,
                             plant_stream_seed(params_, PlantStream::upper_encoder_0, 2))} {}

}  // namespace zenith::plant
