// The whole plant: determinism from the seed, the linearised kinematics against solving every
// step, a solver event (not a jump) at a fold, end-stop events, the gust fault, equilibrium at
// start, the assembly draws of the profiles, the event queue, and no allocation per step.
#include "plant/physics/plant_physics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "plant/physics/assembly_draw.hpp"
#include "plant/physics/mount_deflection.hpp"
#include "plant/physics/plant_model.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::plant {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kSync = 10 * kMs;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Sends each leg's target(t) every SYNC and advances one SYNC period.
class Driver {
 public:
  explicit Driver(PlantPhysics& physics) : physics_(physics), home_(physics.truth().alpha_rad) {}
  template <class F>
  void cycle(F&& target_of_leg, bool enabled = true) {
    const std::int64_t t = physics_.time_ns();
    ++count_;
    for (int i = 0; i < 3; ++i) {
      physics_.set_demand(i, {enabled, false, target_of_leg(i, t), t, count_});
    }
    physics_.advance_to(t + kSync);
  }
  double home(int leg) const { return home_[static_cast<std::size_t>(leg)]; }

 private:
  PlantPhysics& physics_;
  JointAngles home_;
  std::uint32_t count_ = 0;
};

double seconds(std::int64_t t_ns) { return static_cast<double>(t_ns) * 1e-9; }

// A pass: each leg +-amplitude around home at w rad/s, ramped in over the first second.
auto pass(const Driver& d, double amplitude_rad, double w_rad_s) {
  return [&d, amplitude_rad, w_rad_s](int i, std::int64_t t) {
    const double s = seconds(t);
    return d.home(i) + amplitude_rad * std::min(s, 1.0) * std::sin(w_rad_s * s + 2.1 * i);
  };
}

struct Trace {
  std::vector<std::uint32_t> counts;
  std::vector<double> values;
};

Trace run_typical(std::uint64_t seed) {
  PlantParams p = profile("typical");
  p.physics.seed = seed;
  PlantModel plant(p);
  Driver driver(plant.physics());
  Trace trace;
  for (int c = 0; c < 300; ++c) {
    driver.cycle(pass(driver, 0.05, 1.0));
    const MechanismTruth t = plant.physics().truth();
    for (int i = 0; i < 3; ++i) {
      trace.counts.push_back(plant.encoder(i).position_counts(plant.physics().time_ns()));
      trace.values.push_back(t.beta_rad[static_cast<std::size_t>(i)]);
      trace.values.push_back(plant.physics().feedback(i).position_joint_rad);
    }
    trace.values.push_back(t.wind_speed_m_s);
    trace.values.push_back(t.boresight.direction_base.x());
  }
  return trace;
}

TEST(PlantPhysics, SameSeedGivesIdenticalTrajectoriesDifferentSeedsDiffer) {
  const Trace a = run_typical(7);
  const Trace b = run_typical(7);
  const Trace c = run_typical(8);
  ASSERT_EQ(a.values.size(), b.values.size());
  EXPECT_EQ(a.counts, b.counts);
  for (std::size_t k = 0; k < a.values.size(); ++k) {
    ASSERT_TRUE(same_bits(a.values[k], b.values[k])) << "value " << k;
  }
  std::size_t differ = 0;
  for (std::size_t k = 0; k < a.values.size(); ++k) differ += !same_bits(a.values[k], c.values[k]);
  EXPECT_GT(differ, a.values.size() * 9 / 10);
  EXPECT_NE(a.counts, c.counts);
}

TEST(PlantPhysics, LinearisedKinematicsAgreeWithSolvingEveryStep) {
  PlantParams p = profile("typical");
  PlantModel plant(p);
  ForwardSolver reference(plant.physics().geometry());
  Driver driver(plant.physics());
  double beta_err = 0.0, boresight_err = 0.0;
  for (int c = 0; c < 400; ++c) {
    driver.cycle(pass(driver, 0.2, 1.0));  // joint speeds up to ~0.3 rad/s
    const MechanismTruth t = plant.physics().truth();
    // The geometry as the last full solve had it: its temperature and its joints' offsets under
    // the load (they change at each full solve; the kinematics in between hold them).
    ASSERT_EQ(reference.set_geometry(plant.physics().geometry()), SolveStatus::ok);
    const ForwardResult r = reference.solve(t.alpha_rad);
    ASSERT_EQ(r.status, SolveStatus::ok);
    for (std::size_t i = 0; i < 3; ++i) {
      beta_err = std::max(beta_err, std::abs(t.beta_rad[i] - r.beta_rad[i]));
      const double history =
          plant.physics().beta_history().angle_rad(static_cast<int>(i), t.time_ns);
      EXPECT_EQ(history, t.beta_rad[i]);
    }
    // The reflector turns on the platform under the load (mount_deflection.hpp).
    const Eigen::Vector3d b =
        turned(boresight_base(plant.physics().geometry(), r.pose), t.reflector_rotation_rad);
    boresight_err = std::max(boresight_err, b.cross(t.boresight.direction_base).norm());
  }
  EXPECT_LT(beta_err, 1e-7);       // 0.001 LSB of a 16-bit encoder
  EXPECT_LT(boresight_err, 1e-9);  // the truth pose is refined to the solver's precision
  EXPECT_LT(plant.physics().full_solves(), 400u * 10u / 2u);  // not every step
}

TEST(PlantPhysics, SolvingEveryStepIsAvailable) {
  PlantParams p = profile("typical");
  p.physics.kinematics_every_steps = 1;
  PlantModel plant(p);
  Driver driver(plant.physics());
  for (int c = 0; c < 10; ++c) driver.cycle(pass(driver, 0.05, 1.0));
  EXPECT_EQ(plant.physics().full_solves(), 100u + 0u);
}

// The project's first, flat design with 0.1 mm on one lower link: its branch ends in a fold a
// few degrees from zenith (plant/kinematics/forward_solver.hpp).
struct FoldingPlant {
  static PlantParams params() {
    PlantParams p = profile("ideal");
    for (DriveParams& d : p.drives) {
      d.min_joint_rad = -0.6;
      d.max_joint_rad = 1.2;
    }
    p.loads.payload.mass_kg = 1.0;
    return p;
  }
  static GeometryConfig geometry() {
    GeometryConfig g;
    g.hinge_radius_m = 0.100;
    g.link_length_m = 0.080;
    g.platform_separation_m = 0.024;
    g.errors.legs[0].lower_link_error_m = 1e-4;
    return g;
  }
  PlantModel plant{params(), geometry()};
};

TEST(PlantPhysics, DrivingIntoAFoldIsAnEventNotAJump) {
  FoldingPlant f;
  PlantPhysics& physics = f.plant.physics();
  Driver driver(physics);
  const double rate = 0.02;  // rad/s: leg 1 down, legs 2 and 3 up (towards the fold)
  const auto towards = [&](int i, std::int64_t t) {
    const double s = seconds(t);
    return driver.home(i) + (i == 0 ? -rate : rate) * s;
  };
  std::vector<JointAngles> betas;
  PlantEvent failed{};
  bool seen = false;
  for (int c = 0; c < 400 && !seen; ++c) {
    driver.cycle(towards);
    betas.push_back(physics.truth().beta_rad);
    PlantEvent e;
    while (physics.pop_event(e)) {
      if (e.kind == PlantEventKind::solver_failed) {
        failed = e;
        seen = true;
      }
    }
  }
  ASSERT_TRUE(seen) << "no solver event within 4 s";
  EXPECT_TRUE(failed.status == SolveStatus::not_converged ||
              failed.status == SolveStatus::near_singular)
      << to_string(failed.status);
  EXPECT_GT(failed.time_ns, 0);
  EXPECT_LE(failed.time_ns, physics.time_ns());
  EXPECT_EQ(failed.leg, -1);
  // Past the fold: the pose is held (flagged), beta does not move however far alpha goes.
  const MechanismTruth held = physics.truth();
  EXPECT_FALSE(held.pose_valid);
  EXPECT_NE(held.solver_status, SolveStatus::ok);
  for (int c = 0; c < 50; ++c) driver.cycle(towards);
  const MechanismTruth later = physics.truth();
  EXPECT_EQ(later.beta_rad, held.beta_rad);
  EXPECT_NE(later.alpha_rad, held.alpha_rad);
  // No step of beta on the way was larger than the motion itself allows (no jump).
  for (std::size_t k = 1; k < betas.size(); ++k) {
    for (std::size_t i = 0; i < 3; ++i) EXPECT_LT(std::abs(betas[k][i] - betas[k - 1][i]), 2e-3);
  }
  // One event for the whole excursion, then recovery on the way back.
  PlantEvent e;
  while (physics.pop_event(e)) {
    ADD_FAILURE() << to_string(e.kind) << " " << to_string(e.status) << " at " << e.time_ns
                  << " leg " << e.leg << " value " << e.value;
  }
  bool recovered = false;
  for (int c = 0; c < 500 && !recovered; ++c) {
    driver.cycle([&](int i, std::int64_t) { return driver.home(i); });
    while (physics.pop_event(e))
      recovered = recovered || e.kind == PlantEventKind::solver_recovered;
  }
  EXPECT_TRUE(recovered);
  EXPECT_TRUE(physics.truth().pose_valid);
}

TEST(PlantPhysics, EndStopContactIsAnEvent) {
  PlantParams p = profile("ideal");
  const double home = std::asin(nominal::kPlatformSeparation_m / (2 * nominal::kLinkLength_m));
  p.drives[0].max_joint_rad = home + 0.03;
  PlantModel plant(p);
  Driver driver(plant.physics());
  for (int c = 0; c < 100; ++c) {
    driver.cycle([&](int i, std::int64_t) { return driver.home(i) + (i == 0 ? 0.06 : 0.0); });
  }
  PlantEvent e;
  ASSERT_TRUE(plant.physics().pop_event(e));
  EXPECT_EQ(e.kind, PlantEventKind::hard_stop_hit);
  EXPECT_EQ(e.leg, 0);
  EXPECT_NEAR(e.value, home + 0.03, 1e-3);
  EXPECT_TRUE(plant.physics().feedback(0).at_hard_stop);
  for (int c = 0; c < 100; ++c) driver.cycle([&](int i, std::int64_t) { return driver.home(i); });
  ASSERT_TRUE(plant.physics().pop_event(e));
  EXPECT_EQ(e.kind, PlantEventKind::hard_stop_left);
  EXPECT_FALSE(plant.physics().pop_event(e));
}

TEST(PlantPhysics, GustFaultRaisesTheWindTorqueWithTheSquareOfTheSpeed) {
  PlantParams p = profile("ideal");
  p.loads.wind.mean_speed_m_s = 5.0;  // steady wind, no turbulence
  PlantModel plant(p);
  PlantPhysics& physics = plant.physics();
  physics.advance_to(100 * kMs);
  const MechanismTruth calm = physics.truth();
  ASSERT_GT(std::abs(calm.wind_torque_Nm[0]), 0.1);
  physics.set_wind_gust({10.0, 200 * kMs, 1000 * kMs});  // 5 -> 15 m/s at the middle
  physics.advance_to(701 * kMs);
  const MechanismTruth gust = physics.truth();
  EXPECT_NEAR(gust.wind_speed_m_s, 15.0, 1e-3);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(gust.wind_torque_Nm[i] / calm.wind_torque_Nm[i], 9.0, 0.09) << i;
  }
  physics.advance_to(1300 * kMs);
  EXPECT_DOUBLE_EQ(physics.truth().wind_speed_m_s, 5.0);
}

TEST(PlantPhysics, StartsInEquilibriumAndEnablesWithoutAJump) {
  PlantParams p = profile("typical");
  p.loads.wind.mean_speed_m_s = 0.0;
  PlantModel plant(p);
  PlantPhysics& physics = plant.physics();
  const JointAngles start = physics.truth().alpha_rad;
  physics.advance_to(500 * kMs);  // disabled, brake on
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(physics.truth().alpha_rad[i], start[i], 1e-7);
  // Enable and hold what the drives report (their encoders read the motor, ahead of the joint
  // by the backlash and the twist under gravity, plus the homing offset).
  JointAngles reported{};
  for (int i = 0; i < 3; ++i) {
    reported[static_cast<std::size_t>(i)] = physics.feedback(i).position_joint_rad;
  }
  Driver driver(physics);
  double worst = 0.0;
  for (int c = 0; c < 100; ++c) {
    driver.cycle([&](int i, std::int64_t) { return reported[static_cast<std::size_t>(i)]; });
    for (std::size_t i = 0; i < 3; ++i) {
      worst = std::max(worst, std::abs(physics.truth().alpha_rad[i] - start[i]));
    }
  }
  EXPECT_LT(worst, 2e-4);
}

TEST(PlantPhysics, GravityLoadsEveryJointAndItsInertiaIsReflected) {
  const PlantModel plant(profile("ideal"));
  const MechanismTruth t = plant.physics().truth();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT(t.gravity_torque_Nm[i], -1.0);  // pulls the middle joints down
    EXPECT_GT(plant.physics().reflected_inertia_kg_m2()[i], 1.0);
  }
  // Ideal: nominal geometry, so the home boresight is exactly zenith.
  EXPECT_NEAR(t.boresight.elevation_deg, 90.0, 1e-9);
}

TEST(AssemblyDraw, ProfilesDrawWithinAtOrBeyondTolerance) {
  const auto check = [](const std::string& name, double lo, double hi) {
    const PlantParams p = profile(name);
    const AssemblyDraw d = draw_assembly(p);
    const GeometryTolerances& t = p.physics.geometry_tolerance;
    std::vector<std::pair<double, double>> values;  // (value, tolerance)
    for (const LegErrors& leg : d.geometry_errors.legs) {
      for (int k = 0; k < 3; ++k)
        values.push_back({leg.lower_hinge_offset_m[k], t.hinge_position_m});
      for (int k = 0; k < 3; ++k)
        values.push_back({leg.upper_hinge_offset_m[k], t.hinge_position_m});
      for (int k = 0; k < 2; ++k) values.push_back({leg.lower_axis_tilt_rad[k], t.axis_tilt_rad});
      for (int k = 0; k < 2; ++k) values.push_back({leg.upper_axis_tilt_rad[k], t.axis_tilt_rad});
      values.push_back({leg.lower_link_error_m, t.link_length_m});
      values.push_back({leg.upper_link_error_m, t.link_length_m});
    }
    values.push_back({d.geometry_errors.lower_hinge_radius_error_m, t.hinge_radius_m});
    for (std::size_t i = 0; i < 3; ++i) {
      values.push_back({d.upper_zero_offset_rad[i], p.sensors.upper_zero_tolerance_rad});
      values.push_back({d.motor_zero_offset_motor_rad[i],
                        p.sensors.homing_tolerance_joint_rad * p.drives[i].gear_ratio});
    }
    int negative = 0;
    for (const auto& [v, tol] : values) {
      EXPECT_GE(std::abs(v), lo * tol * (1 - 1e-12)) << name;
      EXPECT_LE(std::abs(v), hi * tol * (1 + 1e-12)) << name;
      negative += v < 0;
    }
    if (hi > 0) {
      EXPECT_GT(negative, 0) << name;
      EXPECT_LT(negative, static_cast<int>(values.size())) << name;
    }
  };
  check("ideal", 0.0, 0.0);
  check("typical", 0.0, 1.0);
  check("worn", 0.0, 1.0);
  check("misassembled", 1.0, 1.5);
}

TEST(AssemblyDraw, DependsOnTheSeedOnly) {
  PlantParams a = profile("typical");
  PlantParams b = profile("typical");
  b.drives[1].backlash_arcmin = 9.0;  // not a draw input
  EXPECT_EQ(draw_assembly(a).geometry_errors.legs[1].lower_hinge_offset_m,
            draw_assembly(b).geometry_errors.legs[1].lower_hinge_offset_m);
  b.physics.seed = 2;
  EXPECT_NE(draw_assembly(a).geometry_errors.legs[1].lower_hinge_offset_m,
            draw_assembly(b).geometry_errors.legs[1].lower_hinge_offset_m);
}

TEST(PlantModel, AddsTheDrawnZeroOffsetsToTheEncoders) {
  PlantParams p = profile("misassembled");
  p.sensors.upper[1].zero_offset_rad = 0.01;
  const PlantModel plant(p);
  const double drawn = plant.draw().upper_zero_offset_rad[1];
  EXPECT_DOUBLE_EQ(plant.encoder(1).params().zero_offset_rad, 0.01 + drawn);
  EXPECT_NE(drawn, 0.0);
}

TEST(Profiles, NamesAndUnknownName) {
  ASSERT_EQ(profile_names().size(), 4u);
  for (const auto name : profile_names()) EXPECT_EQ(profile(name).profile, name);
  try {
    (void)profile("pristine");
    FAIL();
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("ideal, typical, worn, misassembled"), std::string::npos);
  }
  EXPECT_EQ(profile("ideal").drives[0].backlash_arcmin, 0.0);
  EXPECT_GT(profile("worn").drives[0].backlash_arcmin,
            profile("typical").drives[0].backlash_arcmin);
  EXPECT_GT(profile("worn").sensors.upper[0].noise_sigma_rad,
            profile("typical").sensors.upper[0].noise_sigma_rad);
  EXPECT_EQ(profile("ideal").sensors.upper[0].noise_sigma_rad, 0.0);
  EXPECT_EQ(profile("ideal").loads.wind.mean_speed_m_s, 0.0);
}

TEST(EventQueue, KeepsTheOldestAndCountsWhatItDropped) {
  EventQueue q;
  for (int k = 0; k < 70; ++k) q.push({k, PlantEventKind::hard_stop_hit, 0, SolveStatus::ok, 0.0});
  EXPECT_EQ(q.size(), EventQueue::kCapacity);
  EXPECT_EQ(q.dropped(), 6u);
  EXPECT_EQ(q.recorded(), 70u);
  PlantEvent e;
  for (std::int64_t k = 0; k < 64; ++k) {
    ASSERT_TRUE(q.pop(e));
    EXPECT_EQ(e.time_ns, k);
  }
  EXPECT_FALSE(q.pop(e));
}

TEST(PlantPhysics, StepsTransmitsAndReportsWithoutAllocating) {
  PlantParams p = profile("worn");
  // Temperatures that change, so that the geometry follows them during the run.
  p.loads.thermal.timeline = {{0.0, 20.0, 0.0, 0.0}, {2.0, 30.0, 5.0, 45.0}};
  p.loads.thermal.update_period_ns = 100 * kMs;
  PlantModel plant(p);
  PlantPhysics& physics = plant.physics();
  Driver driver(physics);
  driver.cycle(pass(driver, 0.02, 1.0));
  DriveFaults fault;
  fault.added_following_error_rad = 1e-4;
  const long before = zenith::testing::allocation_count();
  std::uint32_t sum = 0;
  for (int c = 0; c < 100; ++c) {
    if (c == 50) {
      physics.set_drive_faults(1, fault);
      physics.set_wind_gust({3.0, physics.time_ns(), 200 * kMs});
      plant.encoder(2).set_faults({.stuck = true});
    }
    driver.cycle(pass(driver, 0.02, 1.0));
    for (int i = 0; i < 3; ++i) sum += plant.encoder(i).position_counts(physics.time_ns());
    (void)physics.truth();
    (void)physics.feedback(0);
    PlantEvent e;
    while (physics.pop_event(e)) {
    }
  }
  EXPECT_EQ(zenith::testing::allocation_count(), before);
  EXPECT_GT(sum, 0u);
  EXPECT_GT(physics.truth().leg_temperature_c[0], 24.0);  // the thermal updates ran
}

TEST(PlantPhysics, RejectsAnInitialPoseOutsideTheStopsOrThatDoesNotSolve) {
  PlantParams p = profile("ideal");
  p.physics.initial_joint_rad = 1.5;  // beyond the 65 deg stops
  EXPECT_THROW(PlantModel{p}, std::invalid_argument);
  for (DriveParams& d : p.drives) d.min_joint_rad = -1.5;
  p.physics.initial_joint_rad = -1.2;  // middle joints far below the base: no assembly
  EXPECT_THROW(PlantModel{p}, std::invalid_argument);
}

}  // namespace
}  // namespace zenith::plant
