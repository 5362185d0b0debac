#include "controller/tracking/tracking_config.hpp"

#include <array>
#include <cmath>

#include "controller/tracking/tracking_params.hpp"

namespace zenith::ctl::tracking {
namespace {

struct ModeName {
  TrackingMode mode;
  std::string_view name;
};
constexpr std::array<ModeName, 4> kModeNames{{
    {TrackingMode::kProgram, "program"},
    {TrackingMode::kConicalScan, "conical"},
    {TrackingMode::kCrossScan, "cross"},
    {TrackingMode::kStepTrack, "step"},
}};

}  // namespace

std::string_view to_string(TrackingMode mode) noexcept {
  for (const ModeName& m : kModeNames) {
    if (m.mode == mode) return m.name;
  }
  return "program";
}

std::optional<TrackingMode> parse_tracking_mode(std::string_view text) noexcept {
  for (const ModeName& m : kModeNames) {
    if (m.name == text) return m.mode;
  }
  return std::nullopt;
}

std::string validate(const TrackingConfig& config) {
  if (std::string problem = params::check_tracking_ranges(config); !problem.empty()) {
    return problem;
  }
  if (config.settle_time_s + config.dwell_time_s > config.step_memory_time_s) {
    return "tracking.step_memory_time_s: expected at least settle_time_s + dwell_time_s";
  }
  return {};
}

double loss_curvature_db_rad2(const TrackingConfig& config) noexcept {
  return 12.0 / (config.beamwidth_rad * config.beamwidth_rad);
}

double scan_radius_rad(const TrackingConfig& config) noexcept {
  return config.beamwidth_rad * std::sqrt(config.scan_loss_db / 12.0);
}

double sweep_amplitude_rad(const TrackingConfig& config) noexcept {
  return config.beamwidth_rad * std::sqrt(2.0 * config.scan_loss_db / 12.0);
}

double step_size_rad(const TrackingConfig& config) noexcept {
  return config.step_fraction * config.beamwidth_rad;
}

}  // namespace zenith::ctl::tracking
