// The tables: one line per key, in the file's order. A range here is the only one the reader
// knows; the docs tables are generated from these lines. Values are stored as written (SI units,
// named in the key), so every unit is only a label.
#include "plant/physics/plant_param_tables.hpp"

#include <fmt/format.h>

#include <array>
#include <stdexcept>

namespace zenith::plant::params {
namespace {

constexpr Range in(double lo, double hi) { return Range::at_least(lo, hi); }
constexpr Unit kN = Unit::kNone;
constexpr Unit kI = Unit::kCount;

using D = DriveParams;
const std::array<Param<D>, 28> kDrive{{
    {"gear_ratio", kN, in(1.0, 10000.0), "motor revolutions per joint revolution", &D::gear_ratio},
    {"motor_inertia_kg_m2", kN, in(1e-9, 1.0), "rotor + brake + gear input, motor side",
     &D::motor_inertia_kg_m2, "kg m²"},
    {"joint_inertia_kg_m2", kN, in(0.0, 1e4), "lower link + gear output, joint side",
     &D::joint_inertia_kg_m2, "kg m²"},
    {"motor_viscous_Nm_s_rad", kN, in(0.0, 1.0), "motor side", &D::motor_viscous_Nm_s_rad,
     "N m s/rad"},
    {"motor_coulomb_Nm", kN, in(0.0, 100.0), "motor side (gear no-load running torque)",
     &D::motor_coulomb_Nm, "N m"},
    {"joint_viscous_Nm_s_rad", kN, in(0.0, 1e4), "joint bearing", &D::joint_viscous_Nm_s_rad,
     "N m s/rad"},
    {"joint_coulomb_Nm", kN, in(0.0, 1e4), "joint bearing", &D::joint_coulomb_Nm, "N m"},
    {"backlash_arcmin", kN, in(0.0, 120.0), "total dead band at the gear output",
     &D::backlash_arcmin, "arcmin"},
    {"stiffness_Nm_rad", kN, in(0.0, 1e9), "torsional, joint side; 0: rigid (no backlash then)",
     &D::stiffness_Nm_rad, "N m/rad"},
    {"damping_Nm_s_rad", kN, in(0.0, 1e6), "torsional, while the teeth are in contact",
     &D::damping_Nm_s_rad, "N m s/rad"},
    {"max_motor_speed_rad_s", kN, in(1e-3, 1e4), "0x6080", &D::max_motor_speed_rad_s, "rad/s"},
    {"max_acceleration_rad_s2", kN, in(1e-3, 1e5), "joint side, on the velocity command",
     &D::max_acceleration_rad_s2, "rad/s²"},
    {"max_motor_torque_Nm", kN, in(1e-4, 1e4), "0x6072, peak, motor side", &D::max_motor_torque_Nm,
     "N m"},
    {"quick_stop_decel_rad_s2", kN, in(1e-3, 1e5), "0x6085, joint side",
     &D::quick_stop_decel_rad_s2, "rad/s²"},
    {"min_joint_rad", kN, in(-3.2, 3.2), "lower end stop", &D::min_joint_rad, "rad"},
    {"max_joint_rad", kN, in(-3.2, 3.2), "upper end stop", &D::max_joint_rad, "rad"},
    {"stop_stiffness_Nm_rad", kN, in(1.0, 1e10), "end stops' spring", &D::stop_stiffness_Nm_rad,
     "N m/rad"},
    {"stop_damping_Nm_s_rad", kN, in(0.0, 1e8), "end stops' damper", &D::stop_damping_Nm_s_rad,
     "N m s/rad"},
    {"brake_torque_Nm", kN, in(0.0, 1e4), "holding brake while disabled, motor side",
     &D::brake_torque_Nm, "N m"},
    {"position_bandwidth_hz", kN, in(0.01, 1000.0), "−3 dB of the rigid-body position loop",
     &D::position_bandwidth_hz, "Hz"},
    {"velocity_bandwidth_hz", kN, in(0.02, 5000.0), "velocity loop crossover",
     &D::velocity_bandwidth_hz, "Hz"},
    {"velocity_integral_ratio", kN, in(0.0, 1.0), "PI corner / velocity crossover",
     &D::velocity_integral_ratio},
    {"velocity_filter_hz", kN, in(1.0, 1e5), "first-order filter of the encoder velocity",
     &D::velocity_filter_hz, "Hz"},
    {"velocity_feedforward", kN, in(0.0, 1.5), "gain on the interpolated target velocity",
     &D::velocity_feedforward},
    {"torque_feedforward", kN, in(0.0, 1.5), "acceleration feed-forward gain",
     &D::torque_feedforward},
    {"nominal_sync_period_ns", kI, in(1000.0, 1e10), "interpolation period before two targets",
     &D::nominal_sync_period_ns, "ns"},
    {"standstill_velocity_rad_s", kN, in(1e-9, 100.0), "standstill threshold, joint side",
     &D::standstill_velocity_rad_s, "rad/s"},
    {"standstill_window_ns", kI, in(0.0, 1e10), "below it this long for standstill",
     &D::standstill_window_ns, "ns"},
}};

using U = UpperEncoderParams;
const std::array<Param<U>, 15> kUpperEncoder{{
    {"resolution_bits", kI, in(12.0, 19.0), "single-turn resolution", &U::resolution_bits, "bit"},
    {"zero_offset_rad", kN, in(-7.0, 7.0), "added to β (mounting, preset residual)",
     &U::zero_offset_rad, "rad"},
    {"noise_sigma_rad", kN, in(0.0, 0.1), "white noise per sample", &U::noise_sigma_rad, "rad"},
    {"eccentricity_rad", kN, in(0.0, 0.1), "once-per-revolution error amplitude",
     &U::eccentricity_rad, "rad"},
    {"eccentricity_phase_rad", kN, in(-10.0, 10.0), "its phase", &U::eccentricity_phase_rad, "rad"},
    {"second_harmonic_rad", kN, in(0.0, 0.1), "twice-per-revolution error amplitude",
     &U::second_harmonic_rad, "rad"},
    {"second_harmonic_phase_rad", kN, in(-10.0, 10.0), "its phase", &U::second_harmonic_phase_rad,
     "rad"},
    {"mounting_offset_m", kN, in(0.0, 1e-3), "shaft's radial offset from the joint's axis",
     &U::mounting_offset_m, "m"},
    {"mounting_offset_phase_rad", kN, in(-10.0, 10.0), "direction of that offset",
     &U::mounting_offset_phase_rad, "rad"},
    {"mounting_tilt_rad", kN, in(0.0, 0.1), "shaft's misalignment to the joint's axis",
     &U::mounting_tilt_rad, "rad"},
    {"mounting_tilt_phase_rad", kN, in(-10.0, 10.0), "direction of that tilt",
     &U::mounting_tilt_phase_rad, "rad"},
    {"coupling_radius_m", kN, in(1e-3, 1.0), "where the coupling drives the encoder's shaft",
     &U::coupling_radius_m, "m"},
    {"latency_ns", kI, in(0.0, 1e9), "sampling to transmission", &U::latency_ns, "ns"},
    {"latency_jitter_ns", kI, in(0.0, 1e9), "uniform ±, per transmission", &U::latency_jitter_ns,
     "ns"},
    {"clock_drift_ppm", kN, in(-10000.0, 10000.0), "of the node's cyclic timer",
     &U::clock_drift_ppm, "ppm"},
}};

using M = MotorEncoderParams;
const std::array<Param<M>, 2> kMotorEncoder{{
    {"counts_per_rev", kI, in(4.0, 1u << 30), "per motor revolution", &M::counts_per_rev},
    {"zero_offset_motor_rad", kN, in(-1e6, 1e6), "added to the motor angle (homing residual)",
     &M::zero_offset_motor_rad, "rad"},
}};

using G = GeometryTolerances;
const std::array<Param<G>, 5> kTolerance{{
    {"hinge_position_m", kN, in(0.0, 0.01), "each coordinate of each hinge", &G::hinge_position_m,
     "m"},
    {"hinge_radius_m", kN, in(0.0, 0.01), "lower and upper hinge circle radius", &G::hinge_radius_m,
     "m"},
    {"axis_tilt_rad", kN, in(0.0, 0.05), "each tilt angle of each joint axis", &G::axis_tilt_rad,
     "rad"},
    {"link_length_m", kN, in(0.0, 0.01), "each link", &G::link_length_m, "m"},
    {"boresight_offset_rad", kN, in(0.0, 0.1), "reflector on the platform",
     &G::boresight_offset_rad, "rad"},
}};

using C = JointClearanceParams;
const std::array<Param<C>, 2> kClearance{{
    {"tolerance_m", kN, in(0.0, 1e-3), "the clearance a joint may have (drawn within it)",
     &C::tolerance_m, "m"},
    {"contact_force_N", kN, in(1e-3, 1e3), "joint force below which the ball's side is open",
     &C::contact_force_N, "N"},
}};

using Co = ComplianceParams;
const std::array<Param<Co>, 3> kCompliance{{
    {"link_bending_m_per_N", kN, in(0.0, 1e-3), "each link's end, across the link",
     &Co::link_bending_m_per_N, "m/N"},
    {"link_axial_m_per_N", kN, in(0.0, 1e-3), "each link's end, along the link",
     &Co::link_axial_m_per_N, "m/N"},
    {"reflector_rad_per_Nm", kN, in(0.0, 1e-2), "reflector's turn per N m of the load's moment",
     &Co::reflector_rad_per_Nm, "rad/(N m)"},
}};

using P = PhysicsParams;
const std::array<Param<P>, 5> kPhysics{{
    {"step_ns", kI, in(1000.0, 1e8), "physics step", &P::step_ns, "ns"},
    {"substeps", kI, in(1.0, 64.0), "drive loop and mechanics substeps per step", &P::substeps},
    {"kinematics_every_steps", kI, in(1.0, 1000.0), "full forward solve at least this often",
     &P::kinematics_every_steps},
    {"linearisation_limit_rad", kN, in(1e-9, 0.1), "and whenever α moved this far since",
     &P::linearisation_limit_rad, "rad"},
    {"initial_joint_rad", kN, in(-3.1, 3.1), "initial α of the three joints; nan: the home angle",
     &P::initial_joint_rad, "rad"},
}};

using S = SensorParams;
const std::array<Param<S>, 5> kSensors{{
    {"upper_zero_tolerance_rad", kN, in(0.0, 0.1), "encoder zeroing at assembly",
     &S::upper_zero_tolerance_rad, "rad"},
    {"homing_tolerance_joint_rad", kN, in(0.0, 0.1), "drive homing, joint side",
     &S::homing_tolerance_joint_rad, "rad"},
    {"draw_encoder_phases",
     Unit::kFlag,
     {},
     "draw the encoders' error phases in [0, 2π)",
     &S::draw_encoder_phases},
    {"mounting_offset_tolerance_m", kN, in(0.0, 1e-3), "drawn shaft offset of each encoder",
     &S::mounting_offset_tolerance_m, "m"},
    {"mounting_tilt_tolerance_rad", kN, in(0.0, 0.1), "drawn shaft tilt of each encoder",
     &S::mounting_tilt_tolerance_rad, "rad"},
}};

using Pa = PayloadParams;
const std::array<Param<Pa>, 2> kPayload{{
    {"mass_kg", kN, in(0.0, 1e4), "platform + reflector + feed", &Pa::mass_kg, "kg"},
    {"gravity_m_s2", kN, in(0.0, 100.0), "acceleration of gravity", &Pa::gravity_m_s2, "m/s²"},
}};

using W = WindParams;
const std::array<Param<W>, 7> kWind{{
    {"mean_speed_m_s", kN, in(0.0, 60.0), "at reflector height; 0: no wind", &W::mean_speed_m_s,
     "m/s"},
    {"direction_rad", kN, in(-10.0, 10.0), "azimuth the wind blows towards, from x to y",
     &W::direction_rad, "rad"},
    {"surface_drag_coefficient", kN, in(0.0, 0.1), "Davenport κ; 0: no turbulence",
     &W::surface_drag_coefficient},
    {"length_scale_m", kN, in(1.0, 1e5), "Davenport L", &W::length_scale_m, "m"},
    {"air_density_kg_m3", kN, in(0.0, 10.0), "of the wind", &W::air_density_kg_m3, "kg/m³"},
    {"force_coefficient", kN, in(0.0, 10.0), "reflector drag coefficient C_F",
     &W::force_coefficient},
    {"area_m2", kN, in(0.0, 1000.0), "reflector aperture area", &W::area_m2, "m²"},
}};

const ThermalLimits& kT = kThermalLimits;
using T = ThermalParams;
const std::array<Param<T>, 4> kThermal{{
    {"reference_c", kN, in(kT.min_c, kT.max_c), "built and aligned at this temperature",
     &T::reference_c, "°C"},
    {"link_expansion_per_k", kN, in(0.0, kT.max_expansion_per_k), "links", &T::link_expansion_per_k,
     "1/K"},
    {"platform_expansion_per_k", kN, in(0.0, kT.max_expansion_per_k), "platforms",
     &T::platform_expansion_per_k, "1/K"},
    {"update_period_ns", kI,
     in(static_cast<double>(kT.min_update_period_ns), static_cast<double>(kT.max_update_period_ns)),
     "the geometry follows the timeline at this period", &T::update_period_ns, "ns"},
}};

using Tp = ThermalPoint;
const std::array<Param<Tp>, 4> kThermalPoint{{
    {"at_s", kN, in(0.0, 1e7), "from this time on, in order", &Tp::at_s, "s"},
    {"uniform_c", kN, in(kT.min_c, kT.max_c), "mean temperature of the mount", &Tp::uniform_c,
     "°C"},
    {"gradient_c", kN, in(0.0, kT.max_gradient_c), "warm side minus cold side", &Tp::gradient_c,
     "K"},
    {"gradient_azimuth_deg", kN, in(-360.0, 360.0), "mount azimuth of the warm side",
     &Tp::gradient_azimuth_deg, "°"},
}};

const SiteLimits& kS = kSiteLimits;
using Si = SiteParams;
const std::array<Param<Si>, 5> kSite{{
    {"heading_deg", kN, in(-kS.heading_deg, kS.heading_deg),
     "site azimuth of the mount's +x axis, clockwise from north", &Si::heading_deg, "°"},
    {"tilt_about_x_deg", kN, in(-kS.tilt_deg, kS.tilt_deg),
     "levelling error about the mount's x axis (first)", &Si::tilt_about_x_deg, "°"},
    {"tilt_about_y_deg", kN, in(-kS.tilt_deg, kS.tilt_deg),
     "levelling error about the mount's y axis", &Si::tilt_about_y_deg, "°"},
    {"heading_tolerance_deg", kN, in(0.0, kS.heading_tolerance_deg),
     "residual of the heading survey", &Si::heading_tolerance_deg, "°"},
    {"levelling_tolerance_deg", kN, in(0.0, kS.levelling_tolerance_deg),
     "residual of the levelling, per axis", &Si::levelling_tolerance_deg, "°"},
}};

}  // namespace

std::span<const Param<DriveParams>> drive_params() { return kDrive; }
std::span<const Param<UpperEncoderParams>> upper_encoder_params() { return kUpperEncoder; }
std::span<const Param<MotorEncoderParams>> motor_encoder_params() { return kMotorEncoder; }
std::span<const Param<GeometryTolerances>> tolerance_params() { return kTolerance; }
std::span<const Param<JointClearanceParams>> clearance_params() { return kClearance; }
std::span<const Param<ComplianceParams>> compliance_params() { return kCompliance; }
std::span<const Param<PhysicsParams>> physics_params() { return kPhysics; }
std::span<const Param<SensorParams>> sensor_params() { return kSensors; }
std::span<const Param<PayloadParams>> payload_params() { return kPayload; }
std::span<const Param<WindParams>> wind_params() { return kWind; }
std::span<const Param<ThermalParams>> thermal_params() { return kThermal; }
std::span<const Param<ThermalPoint>> thermal_point_params() { return kThermalPoint; }
std::span<const Param<SiteParams>> site_params() { return kSite; }

}  // namespace zenith::plant::params
