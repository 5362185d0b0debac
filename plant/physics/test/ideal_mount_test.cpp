// The ideal-mount switch: no geometry, zero-offset or site error whatever the profile draws; the
// drives, the encoders' own errors and the loads as the profile has them, with the same random
// streams; explicit values still apply; its YAML key; the summary line.
#include "plant/physics/ideal_mount.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "plant/physics/mount_summary.hpp"
#include "plant/physics/plant_config.hpp"
#include "plant/physics/plant_model.hpp"

namespace zenith::plant {
namespace {

constexpr std::int64_t kMs = 1'000'000;

PlantParams ideal_mount(const std::string& name, std::uint64_t seed) {
  PlantParams p = profile(name);
  p.physics.seed = seed;
  p.ideal_mount = true;
  return p;
}

void expect_same_leg(const LegGeometry& a, const LegGeometry& b) {
  EXPECT_EQ(a.lower_hinge_m, b.lower_hinge_m);
  EXPECT_EQ(a.lower_axis, b.lower_axis);
  EXPECT_EQ(a.lower_link_m, b.lower_link_m);
  EXPECT_EQ(a.upper_hinge_m, b.upper_hinge_m);
  EXPECT_EQ(a.upper_axis, b.upper_axis);
  EXPECT_EQ(a.upper_link_m, b.upper_link_m);
}

TEST(IdealMount, DrawsNoGeometryZeroOffsetOrSiteErrorInAnyProfile) {
  const MechanismGeometry nominal = MechanismGeometry::nominal();
  for (const std::string name : {"typical", "worn", "misassembled"}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const PlantModel plant(ideal_mount(name, seed));
      for (int i = 0; i < 3; ++i) {
        const auto k = static_cast<std::size_t>(i);
        expect_same_leg(plant.physics().geometry().leg(i), nominal.leg(i));
        EXPECT_EQ(plant.params().sensors.upper[k].zero_offset_rad, 0.0) << name << " " << seed;
        EXPECT_EQ(plant.params().sensors.motor[k].zero_offset_motor_rad, 0.0);
      }
      EXPECT_EQ(plant.physics().geometry().boresight_upper(), Eigen::Vector3d::UnitZ());
      EXPECT_EQ(plant.site_draw().heading_error_deg, 0.0);
      EXPECT_EQ(plant.site_draw().tilt_about_x_error_deg, 0.0);
      EXPECT_EQ(plant.site_draw().tilt_about_y_error_deg, 0.0);
      EXPECT_EQ(plant.site().alignment().heading_deg, 0.0);
    }
  }
  // Without the switch the same profiles do draw (so the checks above can fail).
  PlantParams as_built = ideal_mount("typical", 1);
  as_built.ideal_mount = false;
  const PlantModel built(as_built);
  EXPECT_NE(built.physics().geometry().leg(0).lower_link_m, nominal.leg(0).lower_link_m);
  EXPECT_NE(built.params().sensors.upper[0].zero_offset_rad, 0.0);
  EXPECT_NE(built.site_draw().heading_error_deg, 0.0);
}

TEST(IdealMount, KeepsTheProfilesDrivesEncodersAndLoads) {
  for (const std::string name : {"typical", "worn"}) {
    const PlantParams given = ideal_mount(name, 3);
    const PlantParams p = apply_ideal_mount(given);
    for (std::size_t i = 0; i < 3; ++i) {
      const DriveParams& d = p.drives[i];
      const DriveParams& g = given.drives[i];
      EXPECT_EQ(d.backlash_arcmin, g.backlash_arcmin);
      EXPECT_GT(d.backlash_arcmin, 0.0);
      EXPECT_EQ(d.stiffness_Nm_rad, g.stiffness_Nm_rad);
      EXPECT_GT(d.stiffness_Nm_rad, 0.0);
      EXPECT_EQ(d.transmission_error_arcsec, g.transmission_error_arcsec);
      EXPECT_EQ(d.joint_coulomb_Nm, g.joint_coulomb_Nm);
      const UpperEncoderParams& e = p.sensors.upper[i];
      const UpperEncoderParams& ge = given.sensors.upper[i];
      EXPECT_EQ(e.noise_sigma_rad, ge.noise_sigma_rad);
      EXPECT_GT(e.noise_sigma_rad, 0.0);
      EXPECT_EQ(e.eccentricity_rad, ge.eccentricity_rad);
      EXPECT_GT(e.eccentricity_rad, 0.0);
      EXPECT_EQ(e.eccentricity_phase_rad, ge.eccentricity_phase_rad);
      EXPECT_EQ(e.latency_ns, ge.latency_ns);
      EXPECT_EQ(e.latency_jitter_ns, ge.latency_jitter_ns);
      EXPECT_EQ(e.resolution_bits, ge.resolution_bits);
      EXPECT_EQ(p.sensors.motor[i].counts_per_rev, given.sensors.motor[i].counts_per_rev);
    }
    EXPECT_EQ(p.loads.wind.mean_speed_m_s, given.loads.wind.mean_speed_m_s);
    EXPECT_GT(p.loads.wind.mean_speed_m_s, 0.0);
    EXPECT_EQ(p.loads.wind.surface_drag_coefficient, given.loads.wind.surface_drag_coefficient);
    EXPECT_EQ(p.loads.payload.mass_kg, given.loads.payload.mass_kg);
  }
}

// The encoders' own errors and the wind are not only configured but at work, from the same
// random streams as on the as-built mount of the same seed.
TEST(IdealMount, TheEncodersAndTheWindDrawTheSameNumbersAsOnTheBuiltMount) {
  PlantParams built_params = profile("typical");
  built_params.physics.seed = 21;
  PlantParams ideal_params = built_params;
  ideal_params.ideal_mount = true;
  PlantModel built(built_params);
  PlantModel ideal(ideal_params);
  double largest_error = 0.0;
  for (int c = 1; c <= 50; ++c) {
    const std::int64_t t = c * 10 * kMs;
    built.physics().advance_to(t);
    ideal.physics().advance_to(t);
    EXPECT_EQ(built.physics().truth().wind_speed_m_s, ideal.physics().truth().wind_speed_m_s);
    for (int i = 0; i < 3; ++i) {
      (void)built.encoder(i).position_counts(t);
      (void)ideal.encoder(i).position_counts(t);
      const auto error = [](const PlantModel& m, int leg) {
        const EncoderReading& r = m.encoder(leg).last_reading();
        const UpperEncoderParams& e = m.encoder(leg).params();
        return r.measured_rad - r.true_rad - e.zero_offset_rad -
               m.encoder(leg).periodic_error_rad(r.true_rad);
      };
      // The noise alone: the same deviate on both mounts.
      EXPECT_NEAR(error(built, i), error(ideal, i), 1e-15);
      EXPECT_EQ(built.encoder(i).last_reading().sample_ns,
                ideal.encoder(i).last_reading().sample_ns);
      largest_error = std::max(largest_error, std::abs(error(ideal, i)));
    }
  }
  EXPECT_GT(largest_error, 1e-5);  // the noise is there (sigma 2.9e-5 rad)
  EXPECT_GT(std::abs(ideal.physics().truth().wind_torque_Nm[0]), 0.1);
}

TEST(IdealMount, ExplicitErrorsStillApply) {
  PlantParams p = ideal_mount("typical", 4);
  p.sensors.upper[1].zero_offset_rad = 2e-4;
  p.site.heading_deg = 35.0;
  p.site.tilt_about_x_deg = 0.3;
  GeometryConfig g;
  g.errors.legs[2].lower_link_error_m = 1e-4;
  const PlantModel plant(p, g);
  EXPECT_EQ(plant.params().sensors.upper[1].zero_offset_rad, 2e-4);
  EXPECT_EQ(plant.physics().geometry().leg(2).lower_link_m, nominal::kLinkLength_m + 1e-4);
  EXPECT_EQ(plant.physics().geometry().leg(1).lower_link_m, nominal::kLinkLength_m);
  EXPECT_EQ(plant.site().alignment().heading_deg, 35.0);
  EXPECT_EQ(plant.site().alignment().tilt_about_x_deg, 0.3);
}

TEST(IdealMount, OffByDefaultAndInNoProfile) {
  for (const auto name : profile_names()) EXPECT_FALSE(profile(name).ideal_mount) << name;
  const PlantParams typical = profile("typical");
  const PlantParams same = apply_ideal_mount(typical);
  EXPECT_EQ(same.physics.geometry_draw.max_fraction, typical.physics.geometry_draw.max_fraction);
  EXPECT_EQ(same.sensors.zero_offset_draw.max_fraction, 1.0);
  EXPECT_EQ(same.site.site_draw.max_fraction, 1.0);
}

TEST(IdealMount, YamlKey) {
  const auto parse = [](const std::string& text) {
    return parse_plant_model_string(text, "plant.yaml").params;
  };
  EXPECT_FALSE(parse("profile: typical\n").ideal_mount);
  EXPECT_TRUE(parse("profile: worn\nideal_mount: true\n").ideal_mount);
  EXPECT_EQ(parse("ideal_mount: true\nprofile: worn\n").profile, "worn");
  EXPECT_FALSE(parse("ideal_mount: false\n").ideal_mount);
  const auto error = [&](const std::string& text) {
    try {
      (void)parse(text);
    } catch (const PlantConfigError& ex) {
      return std::string(ex.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("profile: typical\nideal_mount: yes\n"),
            "plant.yaml:2: ideal_mount: expected true or false, got \"yes\"");
  EXPECT_EQ(error("ideal_mount: \"true\"\n"),
            "plant.yaml:1: ideal_mount: expected true or false, got \"true\" (a quoted string)");
  EXPECT_EQ(error("ideal_mount: [true]\n"),
            "plant.yaml:1: ideal_mount: expected true or false, got a list of 1 item");
}

TEST(IdealMount, SummaryLineSaysIdealMount) {
  const PlantParams ideal = apply_ideal_mount(ideal_mount("typical", 9));
  const std::string line = describe_mount(ideal, draw_assembly(ideal));
  EXPECT_EQ(line.rfind("mount: ideal mount: ", 0), 0u) << line;
  EXPECT_NE(line.find("profile typical"), std::string::npos) << line;
  PlantParams typical = profile("typical");
  typical.physics.seed = 9;
  const std::string built = describe_mount(typical, draw_assembly(typical));
  EXPECT_EQ(built.find("ideal mount"), std::string::npos) << built;
  EXPECT_EQ(built.rfind("mount: as built (profile typical): geometry drawn at 0..1 x tolerance", 0),
            0u)
      << built;
}

}  // namespace
}  // namespace zenith::plant
