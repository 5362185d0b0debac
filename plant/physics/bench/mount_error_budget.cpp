// What each part of the mount's error model costs in pointing: the typical profile over many
// seeds, with and without the effect, at a few poses across the workspace, in a steady mean wind
// (no turbulence) and with rigid drives (so that the joints sit where they are sent).
//
//   zenith_plant_mount_error_budget [--seeds N]
//
// Two columns per effect: with the lower joints held at the pose's angles ("joints held"), and
// with them moved until the upper joints read the nominal mount's angles at the pose, as a perfect
// workspace loop closed on noise-free upper encoders would ("upper joints held"). The figures are
// the angle between the two boresights, over seeds x poses. The encoders' mounting misalignment
// does not move the mount; its amplitudes are listed instead.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "plant/physics/plant_model.hpp"

namespace {

using namespace zenith::plant;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::int64_t kCycleNs = 10'000'000;

struct Pose {
  double zenith_deg, azimuth_deg;
};
// Home, then out towards the workspace's edge (elevation 15 deg) at several azimuths.
const std::vector<Pose> kPoses = {{0, 0}, {30, 0}, {60, 100}, {75, 200}, {70, 330}};

// The nominal mount's joint angles at a pose (DESIGN.md §2), which are also its upper angles.
JointAngles nominal_angles(const Pose& pose) {
  return nominal_joint_angles(pose.zenith_deg * kDeg, pose.azimuth_deg * kDeg);
}

// The boresight at each pose, reached along a ramp and settled.
std::vector<Eigen::Vector3d> boresights(PlantParams p, bool hold_upper_joints) {
  p.drives = profile("ideal").drives;         // rigid, no backlash or friction
  p.loads.wind.surface_drag_coefficient = 0;  // the mean wind only
  PlantModel plant(p);
  PlantPhysics& physics = plant.physics();
  std::uint32_t count = 0;
  const auto hold = [&](const JointAngles& target, int cycles) {
    for (int c = 0; c < cycles; ++c) {
      const std::int64_t t = physics.time_ns();
      ++count;
      for (int i = 0; i < 3; ++i) {
        physics.set_demand(i, {true, false, target[static_cast<std::size_t>(i)], t, count});
      }
      physics.advance_to(t + kCycleNs);
    }
  };
  std::vector<Eigen::Vector3d> out;
  JointAngles from = physics.truth().alpha_rad;
  for (const Pose& pose : kPoses) {
    const JointAngles to = nominal_angles(pose);
    for (int c = 1; c <= 200; ++c) {
      JointAngles step{};
      for (std::size_t i = 0; i < 3; ++i) step[i] = from[i] + (to[i] - from[i]) * c / 200.0;
      hold(step, 1);
    }
    JointAngles target = to;
    hold(target, 200);
    if (hold_upper_joints) {
      // dbeta/dalpha is close to the identity: a few corrections converge.
      for (int round = 0; round < 6; ++round) {
        const JointAngles beta = physics.truth().beta_rad;
        for (std::size_t i = 0; i < 3; ++i) target[i] += to[i] - beta[i];
        hold(target, 100);
      }
    }
    from = target;
    out.push_back(physics.truth().boresight.direction_base);
  }
  return out;
}

struct Figures {
  double rms_deg = 0, p95_deg = 0, max_deg = 0;
};

Figures figures(std::vector<double> e) {
  Figures f;
  double sum2 = 0;
  for (const double v : e) sum2 += v * v;
  std::sort(e.begin(), e.end());
  f.rms_deg = std::sqrt(sum2 / static_cast<double>(e.size()));
  f.p95_deg = e[(e.size() * 95 + 99) / 100 - 1];  // nearest rank
  f.max_deg = e.back();
  return f;
}

struct Effect {
  const char* name;
  std::function<void(PlantParams&)> remove;
};

}  // namespace

int main(int argc, char** argv) {
  int seeds = 20;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--seeds") == 0 && k + 1 < argc) {
      seeds = std::max(1, std::atoi(argv[++k]));
    } else {
      std::fprintf(stderr, "usage: %s [--seeds N]\n", argv[0]);
      return 2;
    }
  }
  const std::vector<Effect> effects = {
      {"joint clearance",
       [](PlantParams& p) {
         p.physics.joint_clearance.draw = {0, 0};
       }},
      {"link compliance",
       [](PlantParams& p) {
         p.physics.compliance.link_bending_m_per_N = 0;
         p.physics.compliance.link_axial_m_per_N = 0;
       }},
      {"reflector compliance",
       [](PlantParams& p) { p.physics.compliance.reflector_rad_per_Nm = 0; }},
      {"temperature", [](PlantParams& p) { p.loads.thermal.timeline.clear(); }},
      {"all four",
       [](PlantParams& p) {
         p.physics.joint_clearance.draw = {0, 0};
         p.physics.compliance = {0, 0, 0};
         p.loads.thermal.timeline.clear();
       }},
  };
  std::printf("typical profile, seeds 1..%d, %zu poses (zenith angle / azimuth deg:", seeds,
              kPoses.size());
  for (const Pose& p : kPoses) std::printf(" %g/%g", p.zenith_deg, p.azimuth_deg);
  std::printf("), mean wind %g m/s\n\n", profile("typical").loads.wind.mean_speed_m_s);
  std::printf(
      "| effect | joints held: rms / p95 / max (deg) | upper joints held: rms / p95 / "
      "max (deg) |\n|---|---|---|\n");
  for (const Effect& effect : effects) {
    std::vector<double> errors[2];
    for (int seed = 1; seed <= seeds; ++seed) {
      PlantParams with = profile("typical");
      with.physics.seed = static_cast<std::uint64_t>(seed);
      PlantParams without = with;
      effect.remove(without);
      for (int mode = 0; mode < 2; ++mode) {
        const auto a = boresights(with, mode == 1);
        const auto b = boresights(without, mode == 1);
        for (std::size_t k = 0; k < a.size(); ++k) {
          errors[mode].push_back(std::atan2(a[k].cross(b[k]).norm(), a[k].dot(b[k])) / kDeg);
        }
      }
    }
    const Figures open = figures(errors[0]);
    const Figures held = figures(errors[1]);
    std::printf("| %s | %.4f / %.4f / %.4f | %.4f / %.4f / %.4f |\n", effect.name, open.rms_deg,
                open.p95_deg, open.max_deg, held.rms_deg, held.p95_deg, held.max_deg);
  }
  std::vector<double> once, twice;
  for (int seed = 1; seed <= 10 * seeds; ++seed) {
    PlantParams p = profile("typical");
    p.physics.seed = static_cast<std::uint64_t>(seed);
    const PlantModel plant(p);
    for (int i = 0; i < 3; ++i) {
      const UpperEncoderParams& e = plant.encoder(i).params();
      once.push_back(e.mounting_offset_m / e.coupling_radius_m);
      twice.push_back(0.25 * e.mounting_tilt_rad * e.mounting_tilt_rad);
    }
  }
  std::sort(once.begin(), once.end());
  std::sort(twice.begin(), twice.end());
  std::printf(
      "\nupper encoders' mounting (%zu encoders): once per revolution median %.2e rad, "
      "max %.2e rad; twice per revolution median %.2e rad, max %.2e rad\n",
      once.size(), once[once.size() / 2], once.back(), twice[twice.size() / 2], twice.back());
  return 0;
}
