// The error model of the mount as it is built, each effect in a plant standing still at home
// (drives disabled on their brakes, rigid gears: alpha does not move), against a figure computed
// here independently:
//   - joint clearance: the joints part by the clearance against the load, the pointing moves by
//     the amount a mechanism with its hinges moved that way has, flips when the load reverses and
//     does not change when the load only grows;
//   - link compliance: the deflection is the compliance x the force and flips with the load, and
//     the pointing change is linear in the load; the reflector turns by its compliance x the
//     load's moment;
//   - thermal: a uniform rise scales the mechanism and leaves the pointing; a sun-side gradient
//     tilts the boresight towards the warm side by (L sin a / (L cos a - R)) x expansion x
//     gradient; the temperature follows its timeline at the update period;
//   - the upper encoders' drawn phases, the joints' clearances and the encoders' mounting draws:
//     their ranges per profile, the same draw from the same seed, and new streams that leave the
//     existing draws alone;
//   - ideal has none of them; ideal_mount turns off each of the mount's and keeps the encoders'.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <string>

#include "plant/physics/assembly_draw.hpp"
#include "plant/physics/ideal_mount.hpp"
#include "plant/physics/mount_deflection.hpp"
#include "plant/physics/mount_summary.hpp"
#include "plant/physics/plant_model.hpp"

namespace zenith::plant {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr double kPi = std::numbers::pi;

// The ideal profile loaded by a steady wind only (no gravity, no turbulence).
PlantParams windy(double speed_m_s, double direction_rad) {
  PlantParams p = profile("ideal");
  p.loads.payload.gravity_m_s2 = 0.0;
  p.loads.wind.mean_speed_m_s = speed_m_s;
  p.loads.wind.direction_rad = direction_rad;
  return p;
}

// The truth after standing 50 ms (five full solves: the joints' offsets have followed the load).
MechanismTruth standing(const PlantParams& p, const GeometryConfig& g = {}) {
  PlantModel plant(p, g);
  plant.physics().advance_to(50 * kMs);
  return plant.physics().truth();
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The boresight's move from `from` to `to`, as a small rotation vector (base frame).
Eigen::Vector3d moved(const MechanismTruth& from, const MechanismTruth& to) {
  const Eigen::Vector3d& a = from.boresight.direction_base;
  const Eigen::Vector3d& b = to.boresight.direction_base;
  return a.cross(b).normalized() * angle_between(a, b);
}

// Forces through the middle joints that balance the wrench, found here from the platform's six
// equations of equilibrium: leg i pushes at G_i along its upper link and its upper hinge's axis.
std::array<Eigen::Vector3d, 3> balancing_forces(const MechanismGeometry& g,
                                                const JointAngles& alpha, const PlatformPose& pose,
                                                const Eigen::Vector3d& force_N,
                                                const Eigen::Vector3d& moment_Nm) {
  Matrix6d a;
  std::array<Eigen::Vector3d, 3> along{}, axis{};
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3d joint = g.lower_middle_joint_m(i, alpha[k]);
    const Eigen::Vector3d hinge = pose.position_m + pose.rotation * g.leg(i).upper_hinge_m;
    along[k] = (hinge - joint).normalized();
    axis[k] = pose.rotation * g.leg(i).upper_axis;
    const Eigen::Vector3d arm = joint - pose.position_m;
    a.block<3, 1>(0, 2 * i) = along[k];
    a.block<3, 1>(3, 2 * i) = arm.cross(along[k]);
    a.block<3, 1>(0, 2 * i + 1) = axis[k];
    a.block<3, 1>(3, 2 * i + 1) = arm.cross(axis[k]);
  }
  Vector6d w;
  w << -force_N, -moment_Nm;
  const Vector6d x = a.partialPivLu().solve(w);
  std::array<Eigen::Vector3d, 3> out{};
  for (std::size_t k = 0; k < 3; ++k) out[k] = x[2 * k] * along[k] + x[2 * k + 1] * axis[k];
  return out;
}

// The wind's wrench about C as the physics applies it (its drag at the centre of pressure).
void wind_wrench(const PlantParams& p, const PlatformPose& pose, Eigen::Vector3d& force,
                 Eigen::Vector3d& moment) {
  const WindParams& w = p.loads.wind;
  const double drag = 0.5 * w.air_density_kg_m3 * w.force_coefficient * w.area_m2 *
                      w.mean_speed_m_s * w.mean_speed_m_s;
  force = drag * Eigen::Vector3d(std::cos(w.direction_rad), std::sin(w.direction_rad), 0.0);
  moment = (pose.rotation * w.centre_of_pressure_upper_m).cross(force);
}

// The offsets the model gives (base frame), from the truth.
std::array<Eigen::Vector3d, 3> offsets_base(const PlantModel& plant) {
  const MechanismGeometry& g = plant.physics().geometry();
  const MechanismTruth t = plant.physics().truth();
  std::array<Eigen::Vector3d, 3> out{};
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out[k] = g.lower_link_frame_to_base(i, t.alpha_rad[k], t.link_end_offset_m[k]);
  }
  return out;
}

TEST(JointClearance, TheJointsPartByTheClearanceAgainstTheLoadAndTheEncodersSeeIt) {
  PlantParams p = windy(8.0, 0.3);
  p.physics.joint_clearance.radial_m = {2e-5, 1e-5, 3e-5};
  PlantModel plant(p);
  plant.physics().advance_to(50 * kMs);
  const MechanismTruth t = plant.physics().truth();
  const MechanismGeometry& g = plant.physics().geometry();
  Eigen::Vector3d force, moment;
  wind_wrench(p, t.pose, force, moment);
  const auto f = balancing_forces(g, t.alpha_rad, t.pose, force, moment);
  const auto o = offsets_base(plant);
  MechanismGeometry rigid = plant.physics().built_geometry();
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    ASSERT_GT(f[k].norm(), 5.0);
    EXPECT_LT((t.joint_force_N[k] - f[k]).norm(), 1e-6 * f[k].norm()) << i;
    const double c = p.physics.joint_clearance.radial_m[k];
    const Eigen::Vector3d expected = -c * f[k] / std::hypot(f[k].norm(), 1.0);
    EXPECT_LT((o[k] - expected).norm(), 1e-12) << i;
    // The upper link, placed by the pose and the TRUE beta (what the encoder reads), ends where
    // the rigid lower link does, less the gap along the force.
    const Eigen::Vector3d upper_end =
        t.pose.position_m + t.pose.rotation * g.upper_middle_joint_m(i, t.beta_rad[k]);
    const Eigen::Vector3d lower_end = rigid.lower_middle_joint_m(i, t.alpha_rad[k]);
    EXPECT_LT((upper_end - lower_end - expected).norm(), 1e-12) << i;
  }
}

TEST(JointClearance, PointingMovesAsTheHingesMovedByTheGapAndFlipsWhenTheLoadReverses) {
  const auto with_clearance = [](double speed, double direction) {
    PlantParams p = windy(speed, direction);
    p.physics.joint_clearance.radial_m = {2e-5, 2e-5, 2e-5};
    return p;
  };
  const MechanismTruth none = standing(windy(8.0, 0.0));  // rigid: the wind moves nothing
  EXPECT_NEAR(none.boresight.elevation_deg, 90.0, 1e-9);
  const MechanismTruth plus = standing(with_clearance(8.0, 0.0));
  const MechanismTruth minus = standing(with_clearance(8.0, kPi));
  const MechanismTruth stronger = standing(with_clearance(8.0 * std::sqrt(2.0), 0.0));
  const Eigen::Vector3d d_plus = moved(none, plus);
  const Eigen::Vector3d d_minus = moved(none, minus);
  const Eigen::Vector3d d_stronger = moved(none, stronger);
  // The figure: a rigid mechanism with each lower hinge moved by -c F_i / |F_i| (its forces
  // found from the equilibrium above) points where the plant does.
  {
    PlantParams p = with_clearance(8.0, 0.0);
    PlantModel plant(p);
    plant.physics().advance_to(50 * kMs);
    const MechanismTruth t = plant.physics().truth();
    Eigen::Vector3d force, moment;
    wind_wrench(p, t.pose, force, moment);
    const auto f = balancing_forces(plant.physics().geometry(), t.alpha_rad, t.pose, force, moment);
    GeometryErrors e;
    for (std::size_t k = 0; k < 3; ++k) {
      e.legs[k].lower_hinge_offset_m = -2e-5 * f[k] / std::hypot(f[k].norm(), 1.0);
    }
    ForwardSolver solver(MechanismGeometry::with_errors(e));
    const ForwardResult r = solver.solve(t.alpha_rad);
    ASSERT_EQ(r.status, SolveStatus::ok);
    const Eigen::Vector3d expected = boresight_base(solver.geometry(), r.pose);
    EXPECT_LT(angle_between(expected, t.boresight.direction_base), 1e-9);
  }
  EXPECT_GT(d_plus.norm(), 5e-5);  // of the order of c / R
  EXPECT_LT(d_plus.norm(), 1e-3);
  EXPECT_LT((d_minus + d_plus).norm(), 0.01 * d_plus.norm());     // reversed: crossed
  EXPECT_LT((d_stronger - d_plus).norm(), 0.01 * d_plus.norm());  // only grown: stays
}

TEST(Compliance, LinksDeflectByComplianceTimesForceAndFlipWithTheLoad) {
  const auto compliant = [](double speed, double direction) {
    PlantParams p = windy(speed, direction);
    p.physics.compliance.link_bending_m_per_N = 2e-6;
    p.physics.compliance.link_axial_m_per_N = 5e-8;
    return p;
  };
  const PlantParams p = compliant(8.0, 0.5);
  PlantModel plant(p);
  plant.physics().advance_to(50 * kMs);
  const MechanismTruth t = plant.physics().truth();
  const MechanismGeometry& g = plant.physics().geometry();
  Eigen::Vector3d force, moment;
  wind_wrench(p, t.pose, force, moment);
  const auto f = balancing_forces(g, t.alpha_rad, t.pose, force, moment);
  const auto o = offsets_base(plant);
  const MechanismGeometry& rigid = plant.physics().built_geometry();
  const auto deflection = [&](const Eigen::Vector3d& n, const Eigen::Vector3d& load) {
    return 2e-6 * (load - n.dot(load) * n) + 5e-8 * n.dot(load) * n;
  };
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3d lower =
        (rigid.lower_middle_joint_m(i, t.alpha_rad[k]) - rigid.leg(i).lower_hinge_m).normalized();
    const Eigen::Vector3d hinge = t.pose.position_m + t.pose.rotation * g.leg(i).upper_hinge_m;
    const Eigen::Vector3d upper = (hinge - g.lower_middle_joint_m(i, t.alpha_rad[k])).normalized();
    // The lower link's end gives with -F on it; the upper link's under +F.
    const Eigen::Vector3d expected = deflection(lower, -f[k]) - deflection(upper, f[k]);
    EXPECT_LT((o[k] - expected).norm(), 1e-6 * expected.norm() + 1e-13) << i;
    EXPECT_GT(expected.norm(), 1e-5) << i;
  }
  // The pointing change is linear in the load (to first order: the forces shift as the mechanism
  // gives, by about its own relative move): reversed, it flips; doubled, it doubles.
  const MechanismTruth none = standing(windy(4.0, 0.5));
  const Eigen::Vector3d d = moved(none, standing(compliant(4.0, 0.5)));
  const Eigen::Vector3d d_minus = moved(none, standing(compliant(4.0, 0.5 + kPi)));
  const Eigen::Vector3d d_double = moved(none, standing(compliant(4.0 * std::sqrt(2.0), 0.5)));
  EXPECT_GT(d.norm(), 1e-4);
  EXPECT_LT((d_minus + d).norm(), 0.01 * d.norm());
  EXPECT_LT((d_double - 2.0 * d).norm(), 0.01 * d.norm());
}

TEST(Compliance, TheReflectorTurnsByComplianceTimesTheMomentUnseenByTheEncoders) {
  const auto turning = [](double direction) {
    PlantParams p = windy(8.0, direction);
    p.physics.compliance.reflector_rad_per_Nm = 5e-6;
    return p;
  };
  const MechanismTruth rigid = standing(windy(8.0, 0.2));
  const MechanismTruth t = standing(turning(0.2));
  Eigen::Vector3d force, moment;
  wind_wrench(turning(0.2), t.pose, force, moment);
  EXPECT_LT((t.reflector_rotation_rad - 5e-6 * moment).norm(), 1e-12);
  // At home the wind's moment is horizontal, across the wind: the whole of it tilts the beam.
  EXPECT_NEAR(angle_between(rigid.boresight.direction_base, t.boresight.direction_base),
              5e-6 * moment.norm(), 1e-3 * 5e-6 * moment.norm());
  EXPECT_GT(5e-6 * moment.norm(), 1e-5);
  EXPECT_EQ(t.beta_rad, rigid.beta_rad);  // the encoders do not see it
  EXPECT_EQ(t.pose.rotation, rigid.pose.rotation);
  const MechanismTruth minus = standing(turning(0.2 + kPi));
  EXPECT_LT((moved(rigid, minus) + moved(rigid, t)).norm(), 1e-3 * moved(rigid, t).norm());
}

// One material throughout (aluminium), so that a uniform rise is a similarity.
PlantParams at_temperature(double uniform_c, double gradient_c, double azimuth_deg) {
  PlantParams p = profile("ideal");
  p.loads.thermal.reference_c = 20.0;
  p.loads.thermal.link_expansion_per_k = p.loads.thermal.platform_expansion_per_k = 23e-6;
  p.loads.thermal.timeline = {{0.0, uniform_c, gradient_c, azimuth_deg}};
  return p;
}

TEST(Thermal, AUniformRiseScalesTheMechanismAndLeavesThePointing) {
  GeometryConfig as_built;  // with geometry errors: the similarity holds for any geometry
  as_built.errors.legs[0].lower_link_error_m = 5e-5;
  as_built.errors.legs[2].upper_hinge_offset_m = {2e-5, -3e-5, 4e-5};
  as_built.errors.boresight_offset_rad = {3e-4, 0.0};
  const MechanismTruth cold = standing(at_temperature(20.0, 0.0, 0.0), as_built);
  const MechanismTruth warm = standing(at_temperature(50.0, 0.0, 0.0), as_built);
  const double k = 1.0 + 23e-6 * 30.0;
  EXPECT_EQ(warm.leg_temperature_c, (std::array<double, 3>{50.0, 50.0, 50.0}));
  EXPECT_LT(angle_between(cold.boresight.direction_base, warm.boresight.direction_base), 1e-12);
  EXPECT_NEAR(warm.pose.position_m.norm() / cold.pose.position_m.norm(), k, 1e-12);
  EXPECT_GT(k - 1.0, 6e-4);  // the lengths did change: 0.33 m -> +0.23 mm
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(warm.beta_rad[i], cold.beta_rad[i], 1e-12);
  // Steel links on aluminium platforms (the defaults) are no longer similar: the pointing moves,
  // as a small symmetric radius error would.
  PlantParams mixed = at_temperature(50.0, 0.0, 0.0);
  mixed.loads.thermal.link_expansion_per_k = 12e-6;
  const MechanismTruth steel = standing(mixed, as_built);
  const double moved_rad =
      angle_between(cold.boresight.direction_base, steel.boresight.direction_base);
  EXPECT_GT(moved_rad, 1e-9);
  EXPECT_LT(moved_rad, 1e-5);
}

TEST(Thermal, ASunSideGradientTiltsTheBoresightTowardsTheWarmSideByTheDerivedAngle) {
  // Leg i is at T_i = T + g/2 cos(theta_i - az); each leg's links and hinge radii scale by
  // 1 + e (T_i - T_ref), so each middle joint moves out from O with its leg: G_i -> (1 + e_i) G_i.
  // At home G_i = (R - L cos a) e_i + L sin a z: the plane through them rises by L sin a e_i on
  // the side of G_i, which is opposite leg i (R < L cos a). Its normal, and the mirror's boresight
  // at twice the angle, tilt towards the warm side by
  //   (L sin a / (L cos a - R)) x e x g.
  const double r = nominal::kHingeRadius_m, l = nominal::kLinkLength_m;
  const double a = std::asin(nominal::kPlatformSeparation_m / (2 * l));
  const double gradient_c = 10.0, expansion = 23e-6;
  const double expected = l * std::sin(a) / (l * std::cos(a) - r) * expansion * gradient_c;
  for (const double az_deg : {0.0, 30.0, 200.0}) {
    const MechanismTruth t = standing(at_temperature(20.0, gradient_c, az_deg));
    EXPECT_NEAR(90.0 - t.boresight.elevation_deg, expected * 180.0 / kPi,
                0.01 * expected * 180.0 / kPi)
        << az_deg;
    EXPECT_NEAR(std::remainder(t.boresight.azimuth_deg - az_deg, 360.0), 0.0, 0.1) << az_deg;
  }
  EXPECT_NEAR(expected, 2.52e-4, 0.01e-4);  // 0.0145 deg for 10 K
}

TEST(Thermal, TheTemperaturesFollowTheTimelineAtTheUpdatePeriod) {
  PlantParams p = profile("ideal");
  ASSERT_EQ(p.loads.thermal.link_expansion_per_k, 12e-6);  // steel
  p.loads.thermal.timeline = {{2.0, 20.0, 0.0, 0.0}, {12.0, 40.0, 4.0, 90.0}};
  p.loads.thermal.update_period_ns = 1'000'000'000;
  PlantModel plant(p);
  const auto legs = [&](std::int64_t t_ns) {
    plant.physics().advance_to(t_ns);
    return plant.physics().truth().leg_temperature_c;
  };
  EXPECT_EQ(legs(1500 * kMs), (std::array<double, 3>{20.0, 20.0, 20.0}));  // held before
  // At 7 s: halfway, 30 C and 2 K towards +y: legs at 0, 120, 240 deg.
  const std::array<double, 3> mid = legs(7000 * kMs);
  EXPECT_NEAR(mid[0], 30.0, 1e-12);
  EXPECT_NEAR(mid[1], 30.0 + 1.0 * std::sin(2 * kPi / 3), 1e-12);
  EXPECT_NEAR(mid[2], 30.0 - 1.0 * std::sin(2 * kPi / 3), 1e-12);
  EXPECT_EQ(legs(7900 * kMs), mid);  // updated once a second
  EXPECT_NEAR(legs(20000 * kMs)[1], 40.0 + 2.0 * std::sin(2 * kPi / 3), 1e-12);  // held after
  // The geometry follows: leg 2's links are longer by e (T_2 - T_ref).
  EXPECT_NEAR(plant.physics().geometry().leg(1).lower_link_m,
              nominal::kLinkLength_m * (1 + 12e-6 * (40.0 + 2.0 * std::sin(2 * kPi / 3) - 20.0)),
              1e-15);
}

PlantParams seeded(const std::string& name, std::uint64_t seed) {
  PlantParams p = profile(name);
  p.physics.seed = seed;
  return p;
}

TEST(EncoderPhases, DrawnPerEncoderSoThatTheErrorsDoNotCancel) {
  const PlantModel plant(seeded("typical", 3));
  const AssemblyDraw& d = plant.draw();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GE(d.eccentricity_phase_rad[i], 0.0);
    EXPECT_LT(d.eccentricity_phase_rad[i], 2 * kPi);
    EXPECT_GE(d.second_harmonic_phase_rad[i], 0.0);
    EXPECT_LT(d.second_harmonic_phase_rad[i], 2 * kPi);
    const UpperEncoderParams& e = plant.encoder(static_cast<int>(i)).params();
    EXPECT_EQ(e.eccentricity_phase_rad, d.eccentricity_phase_rad[i]);
    EXPECT_EQ(e.second_harmonic_phase_rad, d.second_harmonic_phase_rad[i]);
    EXPECT_GT(e.second_harmonic_rad, 0.0);
    // What the encoder adds: e1 sin(beta + phi1) + e2 sin(2 beta + phi2) (+ its mounting's).
    UpperEncoderParams own = e;
    own.mounting_offset_m = own.mounting_tilt_rad = 0.0;
    const JointHistory history;
    const UpperEncoder alone(own, history, 0, 1);
    for (const double beta : {0.2, 0.6, 1.0}) {
      EXPECT_NEAR(alone.periodic_error_rad(beta),
                  e.eccentricity_rad * std::sin(beta + e.eccentricity_phase_rad) +
                      e.second_harmonic_rad * std::sin(2 * beta + e.second_harmonic_phase_rad),
                  1e-18);
    }
  }
  EXPECT_NE(d.eccentricity_phase_rad[0], d.eccentricity_phase_rad[1]);
  EXPECT_NE(d.eccentricity_phase_rad[1], d.eccentricity_phase_rad[2]);
  EXPECT_NE(d.second_harmonic_phase_rad[0], d.second_harmonic_phase_rad[2]);
  // Their spread over many seeds covers the circle.
  double sum_cos = 0.0, sum_sin = 0.0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const AssemblyDraw a = draw_assembly(seeded("typical", seed));
    for (const double phi : a.eccentricity_phase_rad) {
      sum_cos += std::cos(phi);
      sum_sin += std::sin(phi);
    }
  }
  EXPECT_LT(std::hypot(sum_cos, sum_sin) / 600.0, 0.1);
  // Off: the given phases only.
  PlantParams given = seeded("typical", 3);
  given.sensors.draw_encoder_phases = false;
  given.sensors.upper[1].eccentricity_phase_rad = 0.5;
  const PlantModel exact(given);
  EXPECT_EQ(exact.encoder(1).params().eccentricity_phase_rad, 0.5);
  EXPECT_EQ(exact.encoder(0).params().second_harmonic_phase_rad, 0.0);
}

// |value| within [lo, hi] x tolerance for every seed, and the range used.
void expect_draws_within(const std::string& name, double lo, double hi, double clearance_tol,
                         double offset_tol, double tilt_tol) {
  double largest = 0.0;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const AssemblyDraw d = draw_assembly(seeded(name, seed));
    for (std::size_t i = 0; i < 3; ++i) {
      const std::pair<double, double> values[] = {{d.joint_clearance_m[i], clearance_tol},
                                                  {d.mounting_offset_m[i], offset_tol},
                                                  {d.mounting_tilt_rad[i], tilt_tol}};
      for (const auto& [v, tol] : values) {
        EXPECT_GE(v, lo * tol * (1 - 1e-12)) << name << " " << seed;
        EXPECT_LE(v, hi * tol * (1 + 1e-12)) << name << " " << seed;
        if (tol > 0) largest = std::max(largest, v / tol);
      }
      EXPECT_GE(d.mounting_offset_phase_rad[i], 0.0);
      EXPECT_LT(d.mounting_tilt_phase_rad[i], 2 * kPi);
    }
  }
  if (hi > 0) {
    EXPECT_GT(largest, lo + 0.9 * (hi - lo)) << name;
  }
}

TEST(MountDraws, ClearanceAndEncoderMountingPerProfile) {
  const PlantParams t = profile("typical");
  const double c = t.physics.joint_clearance.tolerance_m;
  const double o = t.sensors.mounting_offset_tolerance_m;
  const double a = t.sensors.mounting_tilt_tolerance_rad;
  ASSERT_GT(c, 0.0);
  expect_draws_within("typical", 0.0, 1.0, c, o, a);
  EXPECT_EQ(profile("worn").physics.joint_clearance.tolerance_m, 3.0 * c);  // worn sockets
  expect_draws_within("worn", 0.0, 1.0, 3.0 * c, o, a);
  expect_draws_within("misassembled", 1.0, 1.5, c, o, a);
  expect_draws_within("ideal", 0.0, 0.0, c, o, a);
  // The draws reach the model: clearance added to the given, mounting as a vector sum.
  PlantParams p = seeded("misassembled", 8);
  p.physics.joint_clearance.radial_m[1] = 1e-5;
  const PlantModel plant(p);
  EXPECT_EQ(plant.params().physics.joint_clearance.radial_m[1],
            1e-5 + plant.draw().joint_clearance_m[1]);
  EXPECT_NEAR(plant.encoder(2).params().mounting_offset_m, plant.draw().mounting_offset_m[2],
              1e-18);
  EXPECT_NEAR(std::remainder(plant.encoder(2).params().mounting_tilt_phase_rad -
                                 plant.draw().mounting_tilt_phase_rad[2],
                             2 * kPi),
              0.0, 1e-12);
}

TEST(MountDraws, SameSeedSameDrawAndTheExistingDrawsDoNotMove) {
  EXPECT_EQ(static_cast<std::uint64_t>(PlantStream::encoder_phases), 5u);
  EXPECT_EQ(static_cast<std::uint64_t>(PlantStream::joint_clearance), 6u);
  EXPECT_EQ(static_cast<std::uint64_t>(PlantStream::encoder_mounting), 7u);
  const AssemblyDraw a = draw_assembly(seeded("typical", 12));
  const AssemblyDraw b = draw_assembly(seeded("typical", 12));
  EXPECT_EQ(a.joint_clearance_m, b.joint_clearance_m);
  EXPECT_EQ(a.mounting_offset_m, b.mounting_offset_m);
  EXPECT_EQ(a.mounting_tilt_phase_rad, b.mounting_tilt_phase_rad);
  EXPECT_EQ(a.eccentricity_phase_rad, b.eccentricity_phase_rad);
  const AssemblyDraw other = draw_assembly(seeded("typical", 13));
  EXPECT_NE(a.joint_clearance_m, other.joint_clearance_m);
  EXPECT_NE(a.second_harmonic_phase_rad, other.second_harmonic_phase_rad);
  // Settings of the new draws leave the geometry and zero-offset draws (and each other) alone.
  PlantParams changed = seeded("typical", 12);
  changed.physics.joint_clearance = {{}, 1e-4, {1.0, 1.5}, 2.0};
  changed.sensors.mounting_draw = {0.5, 0.5};
  changed.sensors.draw_encoder_phases = false;
  const AssemblyDraw c = draw_assembly(changed);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(c.geometry_errors.legs[i].lower_hinge_offset_m,
              a.geometry_errors.legs[i].lower_hinge_offset_m);
    EXPECT_EQ(c.geometry_errors.legs[i].upper_link_error_m,
              a.geometry_errors.legs[i].upper_link_error_m);
    EXPECT_EQ(c.upper_zero_offset_rad[i], a.upper_zero_offset_rad[i]);
    EXPECT_EQ(c.motor_zero_offset_motor_rad[i], a.motor_zero_offset_motor_rad[i]);
    EXPECT_EQ(c.mounting_offset_phase_rad[i], a.mounting_offset_phase_rad[i]);
    EXPECT_EQ(c.eccentricity_phase_rad[i], 0.0);
  }
  EXPECT_EQ(c.geometry_errors.boresight_offset_rad, a.geometry_errors.boresight_offset_rad);
}

// Nothing of the mount's own error model in a plant: no offsets, no reflector turn, the reference
// temperature, no mounting terms.
void expect_no_mount_errors(const PlantModel& plant, const std::string& what) {
  const MechanismTruth t = plant.physics().truth();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(t.link_end_offset_m[i], Eigen::Vector3d::Zero()) << what;
    EXPECT_EQ(t.leg_temperature_c[i], plant.params().loads.thermal.reference_c) << what;
    EXPECT_EQ(plant.params().physics.joint_clearance.radial_m[i], 0.0) << what;
    const UpperEncoderParams& e = plant.encoder(static_cast<int>(i)).params();
    EXPECT_EQ(e.mounting_offset_m, 0.0) << what;
    EXPECT_EQ(e.mounting_tilt_rad, 0.0) << what;
  }
  EXPECT_EQ(t.reflector_rotation_rad, Eigen::Vector3d::Zero()) << what;
  EXPECT_EQ(plant.physics().geometry().leg(0).lower_link_m,
            plant.physics().built_geometry().leg(0).lower_link_m)
      << what;
}

TEST(MountErrors, IdealHasNone) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    PlantModel plant(seeded("ideal", seed));
    plant.physics().advance_to(1500 * kMs);
    expect_no_mount_errors(plant, "ideal");
    for (int i = 0; i < 3; ++i) {
      for (const double beta : {0.1, 0.5, 1.2}) {
        EXPECT_EQ(plant.encoder(i).periodic_error_rad(beta), 0.0);
      }
    }
  }
}

TEST(MountErrors, TypicalHasThemAll) {
  PlantModel plant(seeded("typical", 2));
  plant.physics().advance_to(1500 * kMs);
  const MechanismTruth t = plant.physics().truth();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GT(t.link_end_offset_m[i].norm(), 1e-6);  // clearance and compliance under gravity
    EXPECT_GT(plant.params().physics.joint_clearance.radial_m[i], 0.0);
    EXPECT_GT(plant.encoder(static_cast<int>(i)).params().mounting_offset_m, 0.0);
    EXPECT_GT(plant.encoder(static_cast<int>(i)).params().mounting_tilt_rad, 0.0);
    EXPECT_NE(t.leg_temperature_c[i], 20.0);  // 25 C, 2 K across
  }
  EXPECT_GT(t.reflector_rotation_rad.norm(), 0.0);  // the wind's moment
}

TEST(MountErrors, IdealMountTurnsEachOffAndKeepsTheEncodersOwn) {
  for (const std::string name : {"typical", "worn", "misassembled"}) {
    PlantParams p = seeded(name, 6);
    p.ideal_mount = true;
    PlantModel plant(p);
    plant.physics().advance_to(1500 * kMs);
    expect_no_mount_errors(plant, name + " ideal_mount");
    // The encoders' own harmonics and their drawn phases stay, as on the built mount.
    const PlantModel built(seeded(name, 6));
    for (int i = 0; i < 3; ++i) {
      const UpperEncoderParams& e = plant.encoder(i).params();
      const UpperEncoderParams& b = built.encoder(i).params();
      EXPECT_GT(e.second_harmonic_rad, 0.0);
      EXPECT_EQ(e.second_harmonic_rad, b.second_harmonic_rad);
      EXPECT_EQ(e.eccentricity_phase_rad, b.eccentricity_phase_rad);
      EXPECT_EQ(e.second_harmonic_phase_rad, b.second_harmonic_phase_rad);
      EXPECT_NE(plant.encoder(i).periodic_error_rad(0.5), 0.0);
    }
  }
  // Explicit values of the new kinds still apply (a case's known error).
  PlantParams p = seeded("typical", 6);
  p.ideal_mount = true;
  p.physics.joint_clearance.radial_m = {0.0, 2e-5, 0.0};
  p.sensors.upper[0].mounting_offset_m = 1e-5;
  const PlantModel plant(p);
  EXPECT_EQ(plant.params().physics.joint_clearance.radial_m[1], 2e-5);
  EXPECT_EQ(plant.encoder(0).params().mounting_offset_m, 1e-5);
  EXPECT_GT(plant.physics().truth().link_end_offset_m[1].norm(), 1e-5);
}

TEST(MountErrors, TheSummaryLineNamesThem) {
  PlantParams typical = seeded("typical", 9);
  const std::string built = describe_mount(typical, draw_assembly(typical));
  for (const char* part : {"joint clearance at 0..1 x tolerance (", "encoder mounting at",
                           "compliance 2.6e-08 m/N per link", "temperature 25 C at start"}) {
    EXPECT_NE(built.find(part), std::string::npos) << part << " in " << built;
  }
  typical.ideal_mount = true;
  const PlantParams ideal = apply_ideal_mount(typical);
  const std::string line = describe_mount(ideal, draw_assembly(ideal));
  EXPECT_NE(line.find("ideal mount"), std::string::npos) << line;
  EXPECT_NE(line.find("rigid, at the reference 20 C"), std::string::npos) << line;
}

}  // namespace
}  // namespace zenith::plant
