#include "controller/control/scenarios.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controller/control/overhead_pass.hpp"

namespace zenith::ctl {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

ClosedLoop start_loop(ControlMode mode, const ControlConfig& control,
                      const SimpleMountModelParams& model, const SitePointing& start) {
  ControlConfig c = control;
  ClosedLoop loop(c, model, mount_boresight_from_site(c.alignment, start), 0);
  const ValidationResult r = loop.command(ModeCommand{mode});
  if (!r.accepted) throw std::logic_error("scenario: " + r.reason);
  return loop;
}

void must_accept(const ValidationResult& r) {
  if (!r.accepted) throw std::logic_error("scenario command refused: " + r.reason);
}

ScenarioResult run_hold(ControlMode mode, const ControlConfig& c, const SimpleMountModelParams& m) {
  ClosedLoop loop = start_loop(mode, c, m, {deg_to_rad(75.0), deg_to_rad(60.0)});
  // Arrive from a slew so that the gears are loaded one way, as after any real move.
  must_accept(loop.command(PointToCommand{{deg_to_rad(77.0), deg_to_rad(61.0)}}));
  ScenarioResult result;
  loop.run_until(70 * kSecond, &result.stats, 10 * kSecond);
  return result;
}

ScenarioResult run_step(ControlMode mode, const ControlConfig& c, const SimpleMountModelParams& m) {
  const SitePointing start{deg_to_rad(140.0), deg_to_rad(45.0)};
  ClosedLoop loop = start_loop(mode, c, m, start);
  loop.run_until(3 * kSecond);  // settle the hold first
  must_accept(loop.command(PointToCommand{{start.az_rad, start.el_rad + deg_to_rad(1.0)}}));
  ScenarioResult result;
  result.peak_rate_rad_s = TrapezoidalProfile(deg_to_rad(1.0), c.slew).peak_rate_rad_s();
  loop.run_until(9 * kSecond, &result.stats, 3 * kSecond);
  return result;
}

ScenarioResult run_ramp(ControlMode mode, const ControlConfig& c, const SimpleMountModelParams& m) {
  // Great circle through (az 200°, el 30°) towards (az 250°, el 70°), 0.5°/s.
  const Vec3 from = site_vector_from_pointing({deg_to_rad(200.0), deg_to_rad(30.0)});
  const Vec3 towards = site_vector_from_pointing({deg_to_rad(250.0), deg_to_rad(70.0)});
  const Vec3 axis = from.cross(towards).normalized();
  const double rate = deg_to_rad(0.5);
  const std::int64_t t0 = 2 * kSecond, duration = 80 * kSecond;
  ProgramTrackCommand table;
  for (std::int64_t t = t0; t <= t0 + duration; t += kSecond) {
    const Vec3 s = Eigen::AngleAxisd(rate * static_cast<double>(t - t0) * 1e-9, axis) * from;
    table.points.push_back({t, site_pointing_from_vector(s)});
  }
  ClosedLoop loop = start_loop(mode, c, m, site_pointing_from_vector(from));
  loop.run_until(kSecond);
  must_accept(loop.command(table));
  ScenarioResult result;
  result.peak_rate_rad_s = rate;
  loop.run_until(t0 + duration, &result.stats, t0 + 3 * kSecond);
  return result;
}

ScenarioResult run_pass(double max_el_rad, ControlMode mode, const ControlConfig& c,
                        const SimpleMountModelParams& m) {
  OverheadPass pass;
  pass.max_elevation_rad = max_el_rad;
  pass.culmination_ns = 200 * kSecond;
  const std::int64_t half = pass_half_duration_ns(pass, deg_to_rad(30.0)) / kSecond * kSecond;
  const std::int64_t t0 = pass.culmination_ns - half, t1 = pass.culmination_ns + half;
  const ProgramTrackCommand table = pass_table(pass, t0, t1, kSecond);
  ClosedLoop loop = start_loop(mode, c, m, table.points.front().site);
  loop.run_until(t0 - 2 * kSecond);
  must_accept(loop.command(table));
  ScenarioResult result;
  result.peak_rate_rad_s = pass_peak_rate_rad_s(pass);
  loop.run_until(t1, &result.stats, t0 + 3 * kSecond);
  return result;
}

}  // namespace

RestSweepResult rest_sweep(const ControlConfig& c, const SimpleMountModelParams& m, int poses) {
  RestSweepResult out;
  double sum_square = 0.0;
  std::size_t cycles = 0;
  for (int i = 0; i < poses; ++i) {
    SimpleMountModelParams p = m;
    p.seed = m.seed + static_cast<std::uint64_t>(i);
    if (i % 2) p.drive_zero_offset_rad = {deg_to_rad(0.05), deg_to_rad(-0.03), deg_to_rad(0.02)};
    const double az = 17.0 + 47.0 * i, el = 12.0 + (i * 37) % 78;
    ClosedLoop loop(c, p, boresight_from_pointing({deg_to_rad(az), deg_to_rad(el)}), 0);
    must_accept(loop.command(ModeCommand{ControlMode::kWorkspace}));
    must_accept(loop.command(
        PointToCommand{{deg_to_rad(-az - 1.3), deg_to_rad(el < 89.0 ? el + 0.7 : 88.0)}}));
    loop.run_until(15 * kSecond);
    TrackingStats st;
    loop.run_until(60 * kSecond, &st, 15 * kSecond);
    ++out.poses;
    out.poses_moving += st.target_reversals > 0 || st.target_span_rad > deg_to_rad(1e-4);
    out.target_reversals += st.target_reversals;
    out.max_error_rad = std::max(out.max_error_rad, st.max_error_rad);
    sum_square += st.sum_square_error_rad2;
    cycles += st.cycles;
  }
  out.rms_error_rad = cycles ? std::sqrt(sum_square / static_cast<double>(cycles)) : 0.0;
  return out;
}

LinearResponse linear_step_response(const ControlConfig& control, bool moving) {
  ControlConfig c = control;
  c.gains.rest_deadzone_rad = 0.0;
  SimpleMountModelParams p;
  p.drive.backlash_rad = 0.0;
  p.beta_resolution_bits = 0;
  ClosedLoop loop(c, p, boresight_from_pointing({deg_to_rad(40.0), deg_to_rad(50.0)}), 0);
  if (moving) {
    ProgramTrackCommand ramp;
    for (int i = 0; i <= 20; ++i) {
      ramp.points.push_back(
          {kSecond + i * kSecond, {deg_to_rad(-40.0), deg_to_rad(50.0 + 0.5 * i)}});
    }
    must_accept(loop.command(ramp));
  }
  loop.run_until(5 * kSecond);
  loop.model().set_drive_zero_offset_rad({deg_to_rad(0.005), 0.0, 0.0});  // small: linear
  LinearResponse out;
  Vec2 first = Vec2::Zero();
  for (int k = 0; k < 300; ++k) {
    const Vec2 e = loop.cycle().pointing_error_rad;
    if (k == 0) first = e;
    const double along = e.dot(first) / first.squaredNorm();  // 1 at the start
    if (out.cycles_to_half < 0 && along < 0.5) out.cycles_to_half = k;
    if (out.cycles_to_tenth < 0 && along < 0.1) out.cycles_to_tenth = k;
    out.overshoot = std::max(out.overshoot, -along);
  }
  return out;
}

std::string_view to_string(Scenario scenario) noexcept {
  switch (scenario) {
    case Scenario::kHold:
      return "hold 60 s";
    case Scenario::kStep:
      return "step 1 deg";
    case Scenario::kRamp:
      return "ramp 0.5 deg/s";
    case Scenario::kPassNearZenith:
      return "pass max el 89.9";
    case Scenario::kPassZenith:
      return "pass max el 90.0";
  }
  return "unknown";
}

ScenarioResult run_scenario(Scenario scenario, ControlMode mode, const ControlConfig& control,
                            const SimpleMountModelParams& model) {
  switch (scenario) {
    case Scenario::kHold:
      return run_hold(mode, control, model);
    case Scenario::kStep:
      return run_step(mode, control, model);
    case Scenario::kRamp:
      return run_ramp(mode, control, model);
    case Scenario::kPassNearZenith:
      return run_pass(deg_to_rad(89.9), mode, control, model);
    case Scenario::kPassZenith:
      return run_pass(0.5 * kPi, mode, control, model);
  }
  return {};
}

}  // namespace zenith::ctl
