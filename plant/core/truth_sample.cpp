#include "plant/core/truth_sample.hpp"

#include <Eigen/Geometry>

#include "can_frames/frames/canopen_values.hpp"
#include "plant/core/plant_core.hpp"
#include "plant/faults/fault_kind.hpp"

namespace zenith::plant {
namespace {

// The numbers the truth carries are the contract's (tools/dds/contract/plant_truth.idl).
using can::NmtState;
static_assert(static_cast<int>(NmtState::kBootUp) == zenith_plant_kNmtBootUp &&
              static_cast<int>(NmtState::kStopped) == zenith_plant_kNmtStopped &&
              static_cast<int>(NmtState::kOperational) == zenith_plant_kNmtOperational &&
              static_cast<int>(NmtState::kPreOperational) == zenith_plant_kNmtPreOperational);
constexpr std::uint32_t bit(FaultKind k) { return std::uint32_t{1} << static_cast<unsigned>(k); }
static_assert(bit(FaultKind::kStuck) == zenith_plant_kActiveFaultStuck &&
              bit(FaultKind::kDropout) == zenith_plant_kActiveFaultDropout &&
              bit(FaultKind::kNoiseBurst) == zenith_plant_kActiveFaultNoiseBurst &&
              bit(FaultKind::kJump) == zenith_plant_kActiveFaultJump &&
              bit(FaultKind::kAddedLatency) == zenith_plant_kActiveFaultAddedLatency &&
              bit(FaultKind::kHeartbeatStop) == zenith_plant_kActiveFaultHeartbeatStop &&
              bit(FaultKind::kDriveFault) == zenith_plant_kActiveFaultDriveFault &&
              bit(FaultKind::kStall) == zenith_plant_kActiveFaultStall &&
              bit(FaultKind::kFollowingError) == zenith_plant_kActiveFaultFollowingError &&
              bit(FaultKind::kJam) == zenith_plant_kActiveFaultJam &&
              bit(FaultKind::kWindGust) == zenith_plant_kActiveFaultWindGust &&
              bit(FaultKind::kBusDrop) == zenith_plant_kActiveFaultBusDrop &&
              bit(FaultKind::kBusDelay) == zenith_plant_kActiveFaultBusDelay &&
              bit(FaultKind::kBusCorrupt) == zenith_plant_kActiveFaultBusCorrupt &&
              bit(FaultKind::kRainFade) == zenith_plant_kActiveFaultRainFade &&
              bit(FaultKind::kBlockage) == zenith_plant_kActiveFaultBlockage &&
              bit(FaultKind::kInterference) == zenith_plant_kActiveFaultInterference &&
              bit(FaultKind::kReceiverUnlock) == zenith_plant_kActiveFaultReceiverUnlock &&
              kFaultKindCount == 18);

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

zenith_plant_ReceiverTruth receiver_truth(const rf::ReceiverModel* model) {
  zenith_plant_ReceiverTruth r{};
  if (model == nullptr) return r;
  const rf::RfTruth& rt = model->truth();
  r.present = true;
  for (std::size_t i = 0; i < 3; ++i)
    r.beacon_site[i] = rt.beacon_site[static_cast<Eigen::Index>(i)];
  const SitePointing beacon = site_pointing(rt.beacon_site);
  r.beacon_az_deg = beacon.azimuth_deg;
  r.beacon_el_deg = beacon.elevation_deg;
  r.off_axis_deg = rt.off_axis_rad * kDegPerRad;
  r.gain_db = rt.gain_db;
  r.fade_db = rt.fade_db;
  r.level_dbm = rt.level_dbm;
  r.cn0_dbhz = rt.cn0_dbhz;
  r.locked = rt.locked;
  r.interference = rt.interference;
  return r;
}

}  // namespace

TruthSample truth_sample(const PlantCore& core) {
  const PlantModel& model = core.model();
  const PlantPhysics& physics = model.physics();
  const MechanismTruth mt = physics.truth();
  TruthSample t{};
  t.t_ns = core.start_ns() + mt.time_ns;
  for (std::size_t i = 0; i < 3; ++i) {
    t.alpha_rad[i] = mt.alpha_rad[i];
    t.beta_rad[i] = mt.beta_rad[i];
    t.platform_position_m[i] = mt.pose.position_m[static_cast<Eigen::Index>(i)];
    t.boresight_base[i] = mt.boresight.direction_base[static_cast<Eigen::Index>(i)];
  }
  const Eigen::Quaterniond q(mt.pose.rotation);
  t.platform_quat_wxyz[0] = q.w();
  t.platform_quat_wxyz[1] = q.x();
  t.platform_quat_wxyz[2] = q.y();
  t.platform_quat_wxyz[3] = q.z();
  t.boresight_az_deg = mt.boresight.azimuth_deg;
  t.boresight_el_deg = mt.boresight.elevation_deg;
  // On the sky: through the true heading and levelling (the site draw included).
  const SitePointing sky = model.site().pointing(mt.boresight.direction_base);
  for (std::size_t i = 0; i < 3; ++i) {
    t.boresight_site[i] = sky.direction_site[static_cast<Eigen::Index>(i)];
  }
  t.site_az_deg = sky.azimuth_deg;
  t.site_el_deg = sky.elevation_deg;
  for (int leg = 0; leg < 3; ++leg) {
    const auto i = static_cast<std::size_t>(leg);
    const DriveTruth dt = physics.drive_truth(leg);
    const DriveFeedback fb = physics.feedback(leg);
    const canopen::DriveNode& drive = core.drive(leg);
    auto& d = t.drives[i];
    d.nmt_state = static_cast<std::uint8_t>(drive.nmt_state());
    d.cia402_state = static_cast<std::uint8_t>(drive.drive_state());
    d.statusword = drive.statusword();
    d.target_joint_rad = dt.target_joint_rad;
    d.motor_joint_rad = dt.motor_joint_rad;
    d.joint_velocity_rad_s = dt.joint_velocity_rad_s;
    d.motor_torque_Nm = dt.motor_torque_Nm;
    d.following_error_rad = fb.following_error_rad;
    d.at_limit = fb.at_limit;
    auto& e = t.encoders[i];
    e.nmt_state = static_cast<std::uint8_t>(core.encoder(leg).nmt_state());
    e.last_counts = model.encoder(leg).last_reading().counts;
    e.frames_sent = core.encoder_frames()[i];
  }
  t.active_faults = core.faults().active_mask();
  t.solver_status = static_cast<std::uint8_t>(mt.solver_status);
  t.solver_rcond = mt.solver_rcond;
  t.receiver = receiver_truth(core.receiver_model());
  return t;
}

}  // namespace zenith::plant
