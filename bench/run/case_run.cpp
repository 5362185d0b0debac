#include "bench/run/case_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <memory>

#include "bench/app/process_configs.hpp"
#include "bench/run/atomic_file.hpp"
#include "bench/run/case_artifacts.hpp"
#include "bench/run/case_session.hpp"
#include "bench/run/case_verdict.hpp"
#include "bench/run/interrupt.hpp"
#include "bench/run/plant_calibration.hpp"
#include "bench/run/record_coverage.hpp"
#include "plant/core/plant_setup.hpp"
#include "tools/dds/domain_lease.hpp"

namespace zenith::bench {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kS = 1'000'000'000;
constexpr std::int64_t kCycleNs = 10 * kMs;
// A command goes out this long before it applies; the controller acknowledges it at once.
constexpr std::int64_t kCommandLeadNs = 95 * kMs;
// A restarted controller configures the nodes and enables the drives before it takes commands.
constexpr std::int64_t kRestartBootNs = 1 * kS;

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

struct RunFacts : PlantFacts {
  std::int64_t truth_period_ns = 10 * kMs;
};

RunFacts plant_facts(const TestCase& c) {
  const plant::PlantSetup setup = plant::parse_plant_setup_string(plant_config_yaml(c), "plant");
  RunFacts f;
  f.nodes = setup.nodes;
  f.truth_period_ns = std::llround(1e9 / setup.truth_rate_hz);
  for (int leg = 0; leg < 3; ++leg) {
    f.min_joint_rad[leg] = setup.params.drives[leg].min_joint_rad;
    f.max_joint_rad[leg] = setup.params.drives[leg].max_joint_rad;
  }
  if (c.tracking) {
    f.tracking.centre_period_ns = to_ns(c.tracking->centre_period_s);
    f.tracking.acquire_from_ns = to_ns(c.tracking->at_s);
  }
  // Recovery counts from the end of the last receiver fault that ends.
  for (const Fault& fault : c.faults) {
    if (fault.target != "receiver" || !fault.duration_s) continue;
    f.tracking.signal_back_ns =
        std::max(f.tracking.signal_back_ns, to_ns(fault.at_s + *fault.duration_s));
  }
  return f;
}

/// When the bench sends a command: ahead of its time, and in virtual time at mid-cycle, while
/// the controller waits for its next deadline (docs/acu.md, "Lockstep").
/// In virtual time, the middle of the cycle that holds t (the controller waits for its next
/// deadline then); t itself in real time.
std::int64_t mid_cycle(std::int64_t t, bool virtual_time) {
  return virtual_time ? t - t % kCycleNs + kCycleNs / 2 : t;
}

std::int64_t send_time(const Command& c, std::int64_t now, bool virtual_time) {
  return mid_cycle(std::max<std::int64_t>(now, c.at_ns - kCommandLeadNs), virtual_time);
}

/// When the bench kills the controller for a crash at `at_ns`: in virtual time at the middle of
/// the cycle before the first cycle at or after `at_ns`, while the controller waits for its
/// deadline, so that the same cycles run every time (the cycles from `at_ns` on do not).
std::int64_t crash_time(std::int64_t at_ns, std::int64_t now, bool virtual_time) {
  if (!virtual_time) return at_ns;
  const std::int64_t first_lost_cycle = (at_ns + kCycleNs - 1) / kCycleNs * kCycleNs;
  return std::max(now, first_lost_cycle - kCycleNs / 2);
}

/// What a run that keeps less than everything keeps, in words.
std::string record_note(const CaseRecord& r) {
  return fmt::format(
      "record: {}; {} (the metrics they would give are null: docs/test-cases.md, \"record\")",
      r.every_s ? fmt::format("every telemetry and truth sample read and counted, one per {} s "
                              "of case time kept",
                              *r.every_s)
                : std::string("every sample kept"),
      r.bus_log ? "the bus frames kept (bus.log)" : "no bus frames kept, no bus.log written");
}

/// A station's exchange on zenith-rotctld (case_station.cpp), at its time.
struct StationEvent {
  enum class Kind : std::uint8_t { kSetPos, kGetPos, kProbes } kind;
  std::int64_t at_ns;
};

/// What the station sends, in time order: from the target's start to the case's end, a set_pos
/// every period (the target's direction then, as gpredict sends its satellite's), a get_pos
/// halfway to the next, and the probes once, after the get_pos in the middle. In virtual time
/// each at mid-cycle, while the controller waits: a set_pos acts at the next cycle every run.
std::vector<StationEvent> station_events(const TestCase& c, bool virtual_time) {
  std::vector<StationEvent> out;
  if (!c.rotctld || !c.rotctld->station) return out;
  const std::int64_t period = to_ns(c.rotctld->period_s);
  const std::int64_t end = to_ns(c.duration_s);
  const auto at = [&](std::int64_t t) { return mid_cycle(t, virtual_time); };
  const std::int64_t first = to_ns(target_start_s(c));
  const std::int64_t steps = (end - first + period - 1) / period;
  for (std::int64_t k = 0; k < steps; ++k) {
    const std::int64_t t = first + k * period;
    out.push_back({StationEvent::Kind::kSetPos, at(t)});
    if (t + period / 2 >= end) continue;
    out.push_back({StationEvent::Kind::kGetPos, at(t + period / 2)});
    if (c.rotctld->probes && k == steps / 2) {
      out.push_back({StationEvent::Kind::kProbes, at(t + period / 2)});
    }
  }
  return out;
}

/// The station's exchange now; a set_pos sends the bench's own target at `t_ns`.
void station_act(const StationEvent& e, std::int64_t t_ns, const TargetOracle& target,
                 CaseSession& s) {
  switch (e.kind) {
    case StationEvent::Kind::kSetPos:
      if (const auto want = target.target_at(t_ns)) {
        const SiteDeg d = site_deg(*want);
        s.station_set_pos(d.az_deg, d.el_deg);
      }
      return;
    case StationEvent::Kind::kGetPos:
      s.station_get_pos();
      return;
    case StationEvent::Kind::kProbes:
      s.station_probes();
      return;
  }
}

/// Drives the session through the case: commands at their times (a station's through rotctld
/// instead of the trajectory's), the controller crashes and restarts of the fault timeline, then
/// the rest of the duration.
void play(const TestCase& c, CaseSession& s, bool virtual_time, std::vector<std::string>& notes) {
  std::vector<Command> all = commands_for(c);
  const std::vector<StationEvent> station = station_events(c, virtual_time);
  if (!station.empty()) {  // the station sends the pointing; the bench the rest
    std::erase_if(all, [](const Command& x) { return x.kind != zenith_acu_kCommandTrackingMode; });
  }
  const TargetOracle target(c);
  std::size_t next_station = 0;
  std::vector<Command> pending = all;
  std::vector<const Fault*> crashes;
  for (const Fault& f : c.faults) {
    if (f.site == FaultSite::kController) crashes.push_back(&f);
  }
  std::sort(crashes.begin(), crashes.end(),
            [](const Fault* a, const Fault* b) { return a->at_s < b->at_s; });
  const std::int64_t end = to_ns(c.duration_s);
  std::size_t next_crash = 0;
  bool controller_up = true;
  for (;;) {
    const std::int64_t t_cmd = pending.empty() || !controller_up
                                   ? INT64_MAX
                                   : send_time(pending.front(), s.now(), virtual_time);
    const std::int64_t t_crash =
        next_crash < crashes.size() ? to_ns(crashes[next_crash]->at_s) : INT64_MAX;
    const std::int64_t t_station =
        next_station < station.size() ? std::max(s.now(), station[next_station].at_ns) : INT64_MAX;
    if (std::min({t_cmd, t_crash, t_station}) >= end) break;
    if (t_station <= std::min(t_cmd, t_crash)) {
      s.run_until(t_station);
      // The target at the station's own instant (its second), not the mid-cycle it is sent at.
      const std::int64_t t_target = station[next_station].at_ns - (virtual_time ? kCycleNs / 2 : 0);
      station_act(station[next_station++], t_target, target, s);
      continue;
    }
    if (t_cmd < t_crash) {
      s.run_until(t_cmd);
      s.send(pending.front());
      pending.erase(pending.begin());
      continue;
    }
    const Fault& crash = *crashes[next_crash++];
    if (!controller_up) continue;
    s.run_until(crash_time(t_crash, s.now(), virtual_time));
    s.crash_controller();
    notes.push_back(fmt::format("controller killed (SIGKILL) at {:.3f} s",
                                static_cast<double>(s.now()) * 1e-9));
    if (!crash.restart_after_s) {
      controller_up = false;
      continue;
    }
    const std::int64_t restart = t_crash + to_ns(*crash.restart_after_s);
    if (restart >= end) {
      controller_up = false;
      continue;
    }
    s.run_until(restart);
    s.start_controller();
    notes.push_back(
        fmt::format("controller restarted at {:.3f} s", static_cast<double>(s.now()) * 1e-9));
    const std::int64_t resume = s.now() + (virtual_time ? kRestartBootNs : kCommandLeadNs);
    pending = commands_after_restart(all, s.now(), resume);
  }
  s.run_until(end);
}

/// The operating system's floor in the same run: cyclictest at the controller's interval,
/// priority and CPUs for the rest of the case. A failure to start is a note.
std::unique_ptr<OsFloorRun> start_os_floor(const TestCase& c, CaseSession& s, const RunOptions& o,
                                           std::vector<std::string>& notes) {
  OsFloorOptions f;
  f.interval_us = static_cast<int>(kCycleNs / 1000);
  if (c.placement.controller) {
    f.priority = c.placement.controller->priority;
    f.cpus = c.placement.controller->cpus;
  }
  f.duration_s = std::max(1.0, c.duration_s - static_cast<double>(s.now()) * 1e-9);
  f.json_path = o.out_dir / "os_floor.json";
  f.stderr_log = o.out_dir / "cyclictest.log";
  try {
    auto run = std::make_unique<OsFloorRun>(f);
    std::string line = "os floor: cyclictest";
    for (const auto& a : cyclictest_args(f)) line += " " + a;
    notes.push_back(line);
    return run;
  } catch (const std::exception& e) {
    notes.push_back(fmt::format("os floor not measured: {}", e.what()));
    return nullptr;
  }
}

void finish_os_floor(OsFloorRun& floor, CaseOutcome& out) {
  if (!floor.wait(std::chrono::seconds(5))) floor.stop();  // SIGINT: it writes what it has
  try {
    out.os_floor = floor.result();
  } catch (const std::exception& e) {
    out.notes.push_back(fmt::format("os floor not measured: {}", e.what()));
  }
}

/// Why a run stopped short of the case's end (empty: it did not): then there is no verdict, but
/// what was recorded is kept (the artefacts) for whoever looks into it.
struct CutShort {
  std::string why;
  bool interrupted = false;  ///< by SIGINT or SIGTERM to the bench
};

CutShort play_to_end(const TestCase& c, CaseSession& s, bool virtual_time,
                     std::vector<std::string>& notes) {
  CutShort cut;
  try {
    play(c, s, virtual_time, notes);
    cut.why = s.ended_children("before the case ended");
  } catch (const Interrupted&) {
    cut.interrupted = true;
    cut.why =
        fmt::format("interrupted at {:.3f} s of case time", static_cast<double>(s.now()) * 1e-9);
  } catch (const std::exception& e) {
    // A child that ended is the cause of what failed after it (an unanswered command).
    cut.why = s.ended_children("while the case ran");
    if (cut.why.empty()) cut.why = e.what();
  }
  return cut;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

SessionOptions session_options(const RunOptions& o, TimeMode time, const dds::DomainLease& lease) {
  SessionOptions so;
  so.time = time;
  so.bus = o.bus;
  so.controller_path = o.controller_path;
  so.plant_path = o.plant_path;
  so.canbus_path = o.canbus_path;
  so.rotctld_path = o.rotctld_path;
  so.dir = o.out_dir;
  so.dds_domain = o.dds_domain != 0 ? o.dds_domain : lease.id();
  return so;
}

/// The run folder with what the processes read: the plant's config, the controller's (when the
/// case has one: then true), and the case's file.
bool write_case_inputs(const TestCase& c, const std::filesystem::path& dir) {
  create_out_dir(dir);
  write_file_atomically(dir / "plant.yaml", plant_config_yaml(c));
  // zenith-bench replay finds the case that made bus.log by this.
  write_file_atomically(dir / "case_file", std::filesystem::absolute(c.source).string() + "\n");
  const std::string acu_yaml = controller_config_yaml(c);
  if (!acu_yaml.empty()) write_file_atomically(dir / "acu.yaml", acu_yaml);
  return !acu_yaml.empty();
}

/// The bench's own target; "hold where it is" holds where the plant's truth says the antenna
/// pointed when the trajectory began.
TargetOracle case_target(const TestCase& c, const Collected& d, std::vector<std::string>& notes) {
  TargetOracle target(c);
  if (target.needs_initial_direction() && !set_initial_target(target, d.truth)) {
    notes.push_back("no truth at the trajectory's start: the hold has no target");
  }
  return target;
}

/// The metrics of a case that ran to its end: over the whole case, with the record's coverage
/// and the OS floor, and over each of the extra windows. Returns why the record does not cover
/// the case (empty: it does).
std::vector<std::string> measure(const TestCase& c, const RunOptions& o, const Collected& d,
                                 const RunFacts& facts, const TargetOracle& target,
                                 bool controller_up_at_end, CaseOutcome& out) {
  const std::int64_t end = to_ns(c.duration_s);
  out.metrics = metrics_of(d, facts, target, 0, end);
  const RecordCoverage coverage =
      record_coverage(d, end, facts.truth_period_ns, controller_up_at_end);
  out.metrics["truth_lost"] = coverage.truth_lost;
  out.metrics["truth_gap_max_ms"] = coverage.truth_gap_max_ms;
  if (coverage.telemetry_tail_lost > 0) {
    out.metrics["telemetry_lost"] += coverage.telemetry_tail_lost;
    out.notes.push_back(fmt::format(
        "the controller's telemetry stopped {:.0f} cycles before the end: counted as lost",
        coverage.telemetry_tail_lost));
  }
  if (out.os_floor) {
    out.metrics["os_latency_p50_us"] = out.os_floor->p50_us;
    out.metrics["os_latency_p99_us"] = out.os_floor->p99_us;
    out.metrics["os_latency_p999_us"] = out.os_floor->p999_us;
    out.metrics["os_latency_max_us"] = out.os_floor->max_us;
  }
  for (const Window& w : o.extra_windows) {
    out.windows.push_back({w, metrics_of(d, facts, target, to_ns(w.from_s), to_ns(w.to_s))});
  }
  return coverage.problems;
}

/// Laps of the wall clock, for the phases.
class Laps {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

/// The case from its processes' start to its verdict. Throws what
/// keeps the case from starting.
void run_to_verdict(const TestCase& c, const RunOptions& o, TimeMode time, CaseOutcome& out) {
  if (time == TimeMode::kVirtual && o.bus != "sim") {
    throw std::runtime_error(
        fmt::format("virtual time needs the built-in bus, not {} (use --bus sim, or "
                    "--time realtime)",
                    o.bus));
  }
  Laps laps;
  const RunFacts facts = plant_facts(c);
  // A DDS domain no other run on this machine uses while this case runs.
  const dds::DomainLease lease;
  SessionOptions so = session_options(o, time, lease);
  so.acu_config = write_case_inputs(c, o.out_dir);
  so.truth_period_ns = facts.truth_period_ns;
  if (c.record.decimates() || !c.record.bus_log) {
    out.record = c.record;
    out.notes.push_back(record_note(c.record));
  }
  out.phases.prepare_s = laps.lap();

  auto s = std::make_unique<CaseSession>(c, so);
  out.phases.start_s = laps.lap();
  s->add_bus_faults(c.faults);
  std::unique_ptr<OsFloorRun> floor;
  if (time == TimeMode::kRealtime && c.os_floor) floor = start_os_floor(c, *s, o, out.notes);
  const CutShort cut = play_to_end(c, *s, time == TimeMode::kVirtual, out.notes);
  out.phases.run_s = laps.lap();
  Collected d = std::move(s->finish(cut.why.empty()));
  out.phases.drain_s = laps.lap();
  if (floor) finish_os_floor(*floor, out);
  for (const auto& [who, m] : s->memory()) out.memory.push_back({who, m});
  out.notes.insert(out.notes.begin(), s->notes().begin(), s->notes().end());
  const bool controller_up_at_end = s->controller_meant_up();
  // Nothing below needs the processes. The controller's shutdown in virtual time goes first,
  // alone on the CPUs (beside the writing and the judging it took 10-30 times longer); then
  // the processes end (the DDS participants leave) while the bench writes and judges what
  // they recorded. The future is joined before the domain's lease ends, on every path out.
  s->begin_shutdown();
  const double shutdown_begun_s = laps.lap();
  std::future<double> shutdown = std::async(std::launch::async, [session = std::move(s)]() mutable {
    Laps ended;
    session.reset();
    return ended.lap();
  });
  if (o.recorded) o.recorded();
  for (const Fault& f : c.faults) {
    if (f.site != FaultSite::kController) d.fault_ns.push_back(to_ns(f.at_s));
  }
  const TargetOracle target = case_target(c, d, out.notes);
  // The record is written beside the judging: both only read it (joined before either goes).
  std::future<double> written = std::async(std::launch::async, [&] {
    Laps writing;
    write_artifacts(o.out_dir, d, target);
    return writing.lap();
  });
  if (cut.why.empty()) {
    // The writer reads the frames beside this, not their bits.
    count_frame_bits(d);
    std::vector<std::string> unjudged = measure(c, o, d, facts, target, controller_up_at_end, out);
    judge_case(c, d, facts, target, std::move(unjudged), out);
    out.phases.judge_s = laps.lap();
  } else {
    out.verdict = cut.interrupted ? Verdict::kInterrupted : Verdict::kError;
    out.error = cut.why;
  }
  out.phases.write_s = written.get();
  out.phases.shutdown_s = shutdown_begun_s + shutdown.get();
}

/// `calibration: run`: the case with its plant draw's calibration (made now or from the cache),
/// which the run folder keeps beside the fit's report.
TestCase calibrate_first(const TestCase& c, const RunOptions& o, CaseOutcome& out) {
  const PlantCalibration cal = calibrate_plant(c, o);
  create_out_dir(o.out_dir);
  std::filesystem::copy_file(cal.file, o.out_dir / "calibration.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(cal.fit_report, o.out_dir / "calibration-fit.txt",
                             std::filesystem::copy_options::overwrite_existing);
  out.notes.push_back(
      cal.from_cache
          ? fmt::format("calibrated from the cache ({}): calibration.yaml", cal.key)
          : fmt::format("calibrated first: {} passes and the fit in {:.0f} s (cached as {})",
                        calibration_passes().size(), cal.made_wall_s, cal.key));
  return with_calibration(c, cal.file);
}

}  // namespace

const char* to_string(Verdict v) noexcept {
  switch (v) {
    case Verdict::kPass:
      return "pass";
    case Verdict::kFail:
      return "fail";
    case Verdict::kError:
      return "error";
    case Verdict::kSkipped:
      return "skipped";
    case Verdict::kXfail:
      return "xfail";
    case Verdict::kXpass:
      return "xpass";
    case Verdict::kInterrupted:
      return "interrupted";
  }
  return "?";
}

void apply_expected_failure(const TestCase& c, CaseOutcome& out) {
  if (!c.xfail) return;
  out.xfail = *c.xfail;
  if (out.verdict == Verdict::kFail) out.verdict = Verdict::kXfail;
  if (out.verdict == Verdict::kPass) out.verdict = Verdict::kXpass;
}

CasePhases& CasePhases::operator+=(const CasePhases& o) noexcept {
  calibrate_s += o.calibrate_s;
  prepare_s += o.prepare_s;
  start_s += o.start_s;
  run_s += o.run_s;
  drain_s += o.drain_s;
  shutdown_s += o.shutdown_s;
  write_s += o.write_s;
  judge_s += o.judge_s;
  return *this;
}

std::string phases_text(const CasePhases& p) {
  const std::pair<const char*, double> all[] = {
      {"calibrate", p.calibrate_s}, {"prepare", p.prepare_s},
      {"start", p.start_s},         {"run", p.run_s},
      {"drain", p.drain_s},         {"write", p.write_s},
      {"judge", p.judge_s},         {"shutdown", p.shutdown_s}};
  std::string text;
  for (const auto& [name, s] : all) {
    if (s <= 0.0 && std::string_view(name) == "calibrate") continue;
    text += fmt::format("{}{} {:.3f} s", text.empty() ? "" : ", ", name, s);
  }
  return text + " (write, judge and shutdown side by side)";
}

CaseOutcome run_case(const TestCase& c, const RunOptions& o) {
  CaseOutcome out;
  out.name = c.name;
  const auto t0 = std::chrono::steady_clock::now();
  const TimeMode time = o.time.value_or(c.time);
  out.time = time == TimeMode::kVirtual ? "virtual" : "realtime";
  out.bus = o.bus;
  try {
    if (c.calibration_run()) {
      const TestCase calibrated = calibrate_first(c, o, out);
      out.phases.calibrate_s = seconds_since(t0);
      run_to_verdict(calibrated, o, time, out);
    } else {
      run_to_verdict(c, o, time, out);
    }
  } catch (const Interrupted&) {  // while the processes started
    out.verdict = Verdict::kInterrupted;
    out.error = "interrupted while the case started";
  } catch (const std::exception& e) {
    out.verdict = Verdict::kError;
    out.error = e.what();
  }
  out.wall_s = seconds_since(t0);
  return out;
}

}  // namespace zenith::bench
