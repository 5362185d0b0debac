// Leg temperatures from the timeline and the expansion factors (see the header).
#include "plant/physics/thermal_model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "plant/kinematics/nominal_geometry.hpp"

namespace zenith::plant {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

void check(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument(fmt::format("ThermalParams.{}: {}", field, what));
}

bool within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

struct State {
  double uniform_c, gx_c, gy_c;
};

State state_of(const ThermalPoint& p) {
  const double az = p.gradient_azimuth_deg * kRadPerDeg;
  return {p.uniform_c, p.gradient_c * std::cos(az), p.gradient_c * std::sin(az)};
}

}  // namespace

void validate(const ThermalParams& p) {
  const ThermalLimits& l = kThermalLimits;
  const std::string range_c = fmt::format("must be in [{}, {}]", l.min_c, l.max_c);
  check(within(p.reference_c, l.min_c, l.max_c), "reference_c", range_c);
  const std::string range_e = fmt::format("must be in [0, {}]", l.max_expansion_per_k);
  check(within(p.link_expansion_per_k, 0.0, l.max_expansion_per_k), "link_expansion_per_k",
        range_e);
  check(within(p.platform_expansion_per_k, 0.0, l.max_expansion_per_k), "platform_expansion_per_k",
        range_e);
  check(
      p.update_period_ns >= l.min_update_period_ns && p.update_period_ns <= l.max_update_period_ns,
      "update_period_ns",
      fmt::format("must be in [{}, {}]", l.min_update_period_ns, l.max_update_period_ns));
  check(p.timeline.size() <= l.max_points, "timeline",
        fmt::format("at most {} points", l.max_points));
  for (std::size_t k = 0; k < p.timeline.size(); ++k) {
    const ThermalPoint& t = p.timeline[k];
    const std::string at = fmt::format("timeline[{}]", k);
    check(within(t.at_s, 0.0, 1e7), at + ".at_s", "must be in [0, 1e7]");
    check(k == 0 || t.at_s >= p.timeline[k - 1].at_s, at + ".at_s",
          "must not be before the point before it");
    check(within(t.uniform_c, l.min_c, l.max_c), at + ".uniform_c", range_c);
    check(within(t.gradient_c, 0.0, l.max_gradient_c), at + ".gradient_c",
          fmt::format("must be in [0, {}]", l.max_gradient_c));
    check(within(t.gradient_azimuth_deg, -360.0, 360.0), at + ".gradient_azimuth_deg",
          "must be in [-360, 360]");
  }
}

ThermalModel::ThermalModel(const ThermalParams& params)
    : params_((validate(params), params)),
      active_(!params.timeline.empty() &&
              (params.link_expansion_per_k > 0.0 || params.platform_expansion_per_k > 0.0)) {}

std::array<double, 3> ThermalModel::leg_temperatures_c(std::int64_t t_ns) const noexcept {
  const auto& tl = params_.timeline;
  if (tl.empty()) return {params_.reference_c, params_.reference_c, params_.reference_c};
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  State s = state_of(tl.front());
  if (t_s >= tl.back().at_s) {
    s = state_of(tl.back());
  } else if (t_s > tl.front().at_s) {
    std::size_t k = 1;
    while (tl[k].at_s <= t_s) ++k;  // tl[k - 1].at_s <= t_s < tl[k].at_s
    const State a = state_of(tl[k - 1]);
    const State b = state_of(tl[k]);
    const double f = (t_s - tl[k - 1].at_s) / (tl[k].at_s - tl[k - 1].at_s);
    s = {a.uniform_c + f * (b.uniform_c - a.uniform_c), a.gx_c + f * (b.gx_c - a.gx_c),
         a.gy_c + f * (b.gy_c - a.gy_c)};
  }
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    const double theta = nominal::kHingeAngles_rad[i];
    out[i] = s.uniform_c + 0.5 * (s.gx_c * std::cos(theta) + s.gy_c * std::sin(theta));
  }
  return out;
}

std::array<double, 3> ThermalModel::link_factors(
    const std::array<double, 3>& leg_c) const noexcept {
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    out[i] = 1.0 + params_.link_expansion_per_k * (leg_c[i] - params_.reference_c);
  }
  return out;
}

std::array<double, 3> ThermalModel::platform_factors(
    const std::array<double, 3>& leg_c) const noexcept {
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    out[i] = 1.0 + params_.platform_expansion_per_k * (leg_c[i] - params_.reference_c);
  }
  return out;
}

}  // namespace zenith::plant
