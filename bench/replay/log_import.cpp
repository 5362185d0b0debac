#include "bench/replay/log_import.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "can_frames/frames/emcy.hpp"
#include "can_frames/frames/pdo.hpp"
#include "can_frames/frames/scaling.hpp"
#include "plant/kinematics/boresight.hpp"
#include "plant/kinematics/forward_solver.hpp"
#include "plant/kinematics/site_frame.hpp"

namespace zenith::bench::replay {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr double kTableStepS = 0.5;
// The controller needs about a second to configure the nodes before it takes a track.
constexpr double kFirstRowS = 1.0;
// A stream is silent when its gap exceeds this many of its usual periods.
constexpr double kGapPeriods = 3.0;

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

std::int64_t median_period(const std::vector<std::int64_t>& times) {
  if (times.size() < 3) return 0;
  std::vector<std::int64_t> d;
  for (std::size_t i = 1; i < times.size(); ++i) d.push_back(times[i] - times[i - 1]);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

// Gaps longer than kGapPeriods periods in a periodic stream, and its end before the log's.
void gaps(const std::vector<std::int64_t>& times, std::int64_t log_end, const std::string& target,
          const std::string& kind, const std::string& what, std::vector<ImportedFault>& out) {
  const std::int64_t period = median_period(times);
  if (period <= 0) return;
  const auto threshold = static_cast<std::int64_t>(kGapPeriods * static_cast<double>(period));
  for (std::size_t i = 1; i < times.size(); ++i) {
    const std::int64_t gap = times[i] - times[i - 1];
    if (gap <= threshold) continue;
    out.push_back({seconds(times[i - 1] + period), seconds(times[i] - times[i - 1] - period),
                   target, kind, 0,
                   fmt::format("{} silent from {:.3f} s to {:.3f} s (usual period {:.1f} ms)", what,
                               seconds(times[i - 1]), seconds(times[i]), seconds(period) * 1e3)});
  }
  if (log_end - times.back() > threshold) {
    out.push_back({seconds(times.back() + period), std::nullopt, target, kind, 0,
                   fmt::format("{} silent from {:.3f} s to the end ({:.3f} s)", what,
                               seconds(times.back()), seconds(log_end))});
  }
}

// The pointing the encoders show, every 0.5 s where all three are fresh, from the frames as they
// come: the mechanism as designed is mirror-symmetric (beta = alpha), so its pose from
// alpha := beta (the plant's own solver, warm from row to row) is the pose the encoders read; a
// level mount heading north. It keeps each encoder's last sample, not the log.
class PointingTable {
 public:
  explicit PointingTable(std::vector<TablePoint>& rows)
      : rows_(rows), solver_(plant::MechanismGeometry::nominal()) {}

  // Rows due before a frame at t_ns (a sample at a row's instant counts for it).
  void before(std::int64_t t_ns) {
    while (next_row_ns() < t_ns) emit();
  }
  void sample(int leg, std::int64_t t_ns, double beta_rad) {
    last_[static_cast<std::size_t>(leg)] = {t_ns, beta_rad};
  }
  // The rows up to the log's end.
  void finish(std::int64_t log_end_ns) {
    while (row_s() <= seconds(log_end_ns)) emit();
  }

 private:
  struct Sample {
    std::int64_t t_ns = -1;  ///< -1: none yet
    double beta_rad = 0.0;
  };
  double row_s() const { return kFirstRowS + static_cast<double>(row_) * kTableStepS; }
  std::int64_t next_row_ns() const {
    return static_cast<std::int64_t>(std::llround(row_s() * 1e9));
  }
  void emit() {
    const double t = row_s();
    const std::int64_t t_ns = next_row_ns();
    ++row_;
    plant::JointAngles b{};
    for (std::size_t leg = 0; leg < 3; ++leg) {
      const Sample& s = last_[leg];
      if (s.t_ns < 0 || s.t_ns > t_ns || t_ns - s.t_ns >= 50 * kMs) return;
      b[leg] = s.beta_rad;
    }
    const plant::ForwardResult pose = solver_.solve(b);
    if (pose.status != plant::SolveStatus::ok) return;
    const plant::SitePointing p =
        site_.pointing(plant::boresight_base(solver_.geometry(), pose.pose));
    rows_.push_back({t, p.azimuth_deg, p.elevation_deg});
  }

  std::vector<TablePoint>& rows_;
  plant::ForwardSolver solver_;
  const plant::SiteFrame site_;
  std::array<Sample, 3> last_{};
  std::int64_t row_ = 0;
};

}  // namespace

ImportedCase import_log(const RecordedLog& log, const std::string& name) {
  ImportedCase c;
  c.name = name;
  const can::NodeMap nodes = can::kDefaultNodeMap;
  const std::int64_t log_end = log.frames.empty() ? 0 : log.frames.back().t_ns;
  c.duration_s = std::ceil(seconds(log_end));
  // The periodic streams' times, for their periods and gaps: 8 bytes per SYNC, encoder position
  // and heartbeat frame (about 3.7 kB per second of Zenith's bus), not the frames.
  std::array<std::vector<std::int64_t>, 3> encoder_times;
  std::map<std::uint8_t, std::vector<std::int64_t>> heartbeats;
  std::vector<std::int64_t> syncs;
  const can::EncoderScaling scaling;
  PointingTable table(c.ephemeris);
  for (const LoggedFrame& f : log.frames) {
    const std::uint32_t id = f.frame.id;
    table.before(f.t_ns);
    for (int leg = 0; leg < 3; ++leg) {
      if (id != 0x180u + nodes.encoder_nodes[leg]) continue;
      can::EncoderPosition p;
      if (!can::decode(f.frame, p).ok()) continue;
      table.sample(leg, f.t_ns, can::encoder_counts_to_rad(scaling, p.position_counts));
      encoder_times[leg].push_back(f.t_ns);
    }
    if (id == 0x080 && f.side == Side::kController) syncs.push_back(f.t_ns);
    if ((id & 0x780) == 0x700 && f.side == Side::kPlant) {
      heartbeats[static_cast<std::uint8_t>(id & 0x7F)].push_back(f.t_ns);
    }
    if ((id & 0x780) == 0x080 && id != 0x080) {
      can::Emergency e;
      if (!can::decode(f.frame, e).ok() || e.error_code == 0) continue;
      const can::NodeInfo who = can::find_node(nodes, static_cast<std::uint8_t>(id & 0x7F));
      if (who.role == can::NodeRole::kDrive) {
        c.faults.push_back({seconds(f.t_ns), std::nullopt, fmt::format("drive_{}", who.leg),
                            "drive_fault", e.error_code,
                            fmt::format("EMCY 0x{:04X} from drive {} at {:.3f} s (line {})",
                                        e.error_code, who.leg, seconds(f.t_ns), f.line_number)});
      } else {
        c.notes.push_back(
            fmt::format("EMCY 0x{:04X} from node 0x{:02X} at {:.3f} s: no plant "
                        "fault reproduces it",
                        e.error_code, id & 0x7F, seconds(f.t_ns)));
      }
    }
  }
  table.finish(log_end);
  for (int leg = 0; leg < 3; ++leg) {
    if (encoder_times[leg].empty()) continue;
    gaps(encoder_times[leg], log_end, fmt::format("encoder_{}", leg + 1), "dropout",
         fmt::format("encoder {} position frames", leg + 1), c.faults);
  }
  for (const auto& [node, times] : heartbeats) {
    const can::NodeInfo who = can::find_node(nodes, node);
    // The fault timeline stops heartbeats of drives and encoders only.
    if (who.role != can::NodeRole::kDrive && who.role != can::NodeRole::kEncoder) continue;
    const std::string target =
        fmt::format("{}_{}", who.role == can::NodeRole::kDrive ? "drive" : "encoder", who.leg);
    gaps(times, log_end, target, "heartbeat_stop", fmt::format("{} heartbeats", target), c.faults);
  }
  if (!syncs.empty()) {
    std::vector<ImportedFault> sync_gaps;
    gaps(syncs, log_end, "bus", "frame_loss", "SYNC", sync_gaps);
    for (auto& g : sync_gaps) c.faults.push_back(g);
  }
  std::sort(c.faults.begin(), c.faults.end(),
            [](const ImportedFault& a, const ImportedFault& b) { return a.at_s < b.at_s; });
  if (c.ephemeris.size() < 2) {
    c.notes.push_back("fewer than two pointings from the encoders: the case holds instead");
  }
  return c;
}

std::string ephemeris_csv(const ImportedCase& c) {
  std::string s = "t_s,az_deg,el_deg\n";
  for (const auto& p : c.ephemeris)
    s += fmt::format("{:.3f},{:.6f},{:.6f}\n", p.t_s, p.az_deg, p.el_deg);
  return s;
}

// A file name in a YAML comment: a line end in it would end the comment and add to the case.
std::string comment_safe(std::string_view text) {
  std::string out(text);
  for (char& ch : out) {
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7F) ch = '?';
  }
  return out;
}

std::string case_yaml(const ImportedCase& c, const std::string& log_name,
                      const std::string& csv_name) {
  std::string y;
  y += fmt::format("# Imported by zenith-bench import from {}. Edit the criteria to taste.\n",
                   comment_safe(log_name));
  for (const auto& n : c.notes) y += "# note: " + comment_safe(n) + "\n";
  y += fmt::format("name: {}\n", c.name);
  // Double-quoted YAML takes fmt's escapes (\", \\, \n, \xNN, \uNNNN).
  y += fmt::format("description: {:?}\n",
                   fmt::format("Reproduces {} ({} fault(s) found)", log_name, c.faults.size()));
  y += "tags: [imported]\n";
  y += fmt::format("duration_s: {}\n", c.duration_s);
  if (c.ephemeris.size() >= 2) {
    y += "# The pointing the log's upper encoders show (the patent's estimate), every 0.5 s.\n";
    y += fmt::format("trajectory: {{kind: ephemeris, file: {:?}}}\n", csv_name);
  } else {
    y += "trajectory: {kind: hold}\n";
  }
  y += "plant: {profile: typical}\n";
  double first_fault = c.duration_s;
  if (!c.faults.empty()) {
    y += "faults:\n";
    for (const auto& f : c.faults) {
      y += fmt::format("  # {}\n", f.evidence);
      y += fmt::format("  - {{at_s: {:.3f}, ", f.at_s);
      if (f.duration_s) y += fmt::format("duration_s: {:.3f}, ", *f.duration_s);
      y += fmt::format("target: {}, kind: {}", f.target, f.kind);
      if (f.kind == "drive_fault") y += fmt::format(", emcy_code: 0x{:04X}", f.code);
      if (f.kind == "frame_loss") y += ", id: 0x080";
      y += "}\n";
      first_fault = std::min(first_fault, f.at_s);
    }
  }
  y += "criteria:\n";
  y += "  - {metric: telemetry_lost, max: 0}\n";
  if (first_fault > 3.0) {
    y += fmt::format(
        "  - {{metric: pointing_error_max_deg, max: 0.2, window: {{from_s: 2, to_s: "
        "{:.3f}}}}}\n",
        first_fault);
  }
  if (!c.faults.empty()) {
    y += "  - {metric: fault_detect_ms, max: 50}\n";
    y += "  - {metric: safe_state_ms, max: 50}\n";
  }
  return y;
}

}  // namespace zenith::bench::replay
