// control: the control law's mode, geometry, site alignment, limits, gains and timing. The keys,
// units and ranges are the tables of controller/control/control_params.hpp.
#include <fmt/format.h>

#include "controller/config/acu_sections.hpp"
#include "controller/control/control_params.hpp"

namespace zenith::ctl::acu_yaml {
namespace {

void read_geometry(const Fields& f, const Entry& section, MountGeometry& g) {
  f.read(section, f.params(params::geometry_params(), g));
}

void read_alignment(const Fields& f, const Entry& section, MountAlignment& a) {
  f.read(section, f.params(params::alignment_params(), a));
}

void read_joints(const Fields& f, const Entry& section, JointLimits& j) {
  const auto given = f.read(section, f.params(params::joint_params(), j));
  if (!(j.min_rad < j.max_rad)) {
    f.reader().fail(loc_of(given, {"max_deg", "min_deg"}, section.loc),
                    fmt::format("min_deg ({:.6g}) must be below max_deg ({:.6g})",
                                rad_to_deg(j.min_rad), rad_to_deg(j.max_rad)));
  }
}

void read_trajectory(const Fields& f, const Entry& section, TrajectoryLimits& t) {
  f.read(section, f.params(params::trajectory_params(), t));
}

void read_gains(const Fields& f, const Entry& section, LoopGains& g) {
  f.read(section, f.params(params::gain_params(), g));
}

void read_stow(const Fields& f, const Entry& section, Pointing& p) {
  f.read(section, f.params(params::stow_params(), p));
}

void read_workspace(const Fields& f, const Entry& section, WorkspaceLimits& w) {
  f.read(section, f.params(params::workspace_params(), w));
}

}  // namespace

void read_control(const Fields& f, const Entry& section, ControlConfig& c, ControlMode& mode) {
  const YamlReader& r = f.reader();
  std::vector<Fields::Field> fields = {
      Fields::custom("mode",
                     [&](const Entry& e) {
                       mode = r.choice(e.value, e.loc, {"joint", "workspace"}) == "joint"
                                  ? ControlMode::kJoint
                                  : ControlMode::kWorkspace;
                     }),
      f.section("geometry", read_geometry, c.geometry),
      f.section("alignment", read_alignment, c.alignment),
      f.section("joints", read_joints, c.joints),
      f.section("slew", read_trajectory, c.slew),
      f.section("track", read_trajectory, c.track),
      f.section("gains", read_gains, c.gains),
      f.section("stow", read_stow, c.stow_mount),
      f.section("workspace", read_workspace, c.workspace)};
  for (Fields::Field& scalar : f.params(params::control_params(), c)) {
    fields.push_back(std::move(scalar));
  }
  f.read(section, fields);
}

}  // namespace zenith::ctl::acu_yaml
