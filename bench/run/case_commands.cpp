#include "bench/run/case_commands.hpp"

#include <algorithm>
#include <cmath>

#include "bench/oracle/trajectory_table.hpp"

namespace zenith::bench {
namespace {

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

std::uint8_t tracking_code(const std::string& mode) {
  if (mode == "conical") return zenith_acu_kTrackingConical;
  if (mode == "cross") return zenith_acu_kTrackingCross;
  if (mode == "step") return zenith_acu_kTrackingStep;
  return zenith_acu_kTrackingProgram;
}

bool is_tracking(const Command& c) { return c.kind == zenith_acu_kCommandTrackingMode; }

}  // namespace

std::vector<Command> commands_for(const TestCase& c) {
  std::vector<Command> out;
  const std::int64_t start = to_ns(c.start_s);
  if (const auto* h = std::get_if<HoldTrajectory>(&c.trajectory)) {
    if (h->at) out.push_back({zenith_acu_kCommandPointTo, start, h->at->az_deg, h->at->el_deg, {}});
  } else if (const auto* s = std::get_if<StepTrajectory>(&c.trajectory)) {
    out.push_back({zenith_acu_kCommandPointTo, start, s->from.az_deg, s->from.el_deg, {}});
    out.push_back(
        {zenith_acu_kCommandPointTo, start + to_ns(s->at_s), s->to.az_deg, s->to.el_deg, {}});
  } else if (const auto* p = std::get_if<PointsTrajectory>(&c.trajectory)) {
    double t = c.start_s;
    for (const auto& d : p->points) {
      out.push_back({zenith_acu_kCommandPointTo, to_ns(t), d.at.az_deg, d.at.el_deg, {}});
      t += d.dwell_s;
    }
  } else {
    Command track{zenith_acu_kCommandProgramTrack, start, 0, 0, {}};
    for (const TablePoint& row : expand_trajectory(c, 0.5)) {
      track.points.push_back({to_ns(row.t_s), row.az_deg, row.el_deg});
    }
    // An ephemeris's times are from case start (its start_s is 0): the track applies from its
    // first row, when the controller is up.
    if (std::holds_alternative<EphemerisTrajectory>(c.trajectory) && !track.points.empty()) {
      track.at_ns = std::max(track.at_ns, track.points.front().t_ns);
    }
    if (track.points.size() >= 2) out.push_back(std::move(track));
  }
  // The tracking mode among the pointing commands, in time order (after one at the same time).
  if (c.tracking) {
    Command mode{zenith_acu_kCommandTrackingMode, to_ns(c.tracking->at_s), 0, 0, {}};
    mode.mode = tracking_code(c.tracking->mode);
    out.insert(std::upper_bound(out.begin(), out.end(), mode.at_ns,
                                [](std::int64_t t, const Command& x) { return t < x.at_ns; }),
               std::move(mode));
  }
  return out;
}

std::vector<Command> commands_after_restart(const std::vector<Command>& commands,
                                            std::int64_t now_ns, std::int64_t resume_ns) {
  std::vector<Command> out;
  // The pointing command in effect, and apart from it the tracking mode in effect (a restarted
  // controller starts in its configured one).
  std::size_t in_effect = commands.size(), tracking_in_effect = commands.size();
  for (std::size_t i = 0; i < commands.size(); ++i) {
    if (commands[i].at_ns > now_ns) {
      out.push_back(commands[i]);
    } else if (is_tracking(commands[i])) {
      tracking_in_effect = i;
    } else {
      in_effect = i;
    }
  }
  if (tracking_in_effect < commands.size()) {
    out.insert(out.begin(), commands[tracking_in_effect]);
    out.front().at_ns = resume_ns;
  }
  // A program track joins its table where the clock is (an acquisition slew first), so the
  // same table serves again.
  if (in_effect < commands.size()) {
    out.insert(out.begin(), commands[in_effect]);
    out.front().at_ns = resume_ns;
  }
  return out;
}

}  // namespace zenith::bench
