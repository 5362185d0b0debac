#include "bench/run/case_run.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>

#include "acu.h"
#include "bench/app/process_configs.hpp"
#include "bench/cases/trajectory_table.hpp"
#include "can_frames/log/log_writer.hpp"
#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/sim_bus.hpp"
#include "controller/acu/acu_dds.hpp"
#include "plant/truth/truth_publisher.hpp"
#include "tools/dds/domain_lease.hpp"
#include "tools/dds/entity.hpp"

namespace zenith::bench {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kS = 1'000'000'000;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Lowest elevation a table point may ask for: the ACU refuses tables that leave the workspace
// (about 10°); the bench trims a pass to the part above this.
constexpr double kMinTableElevationDeg = 15.0;

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

/// A child process that gets SIGTERM when the bench dies, and SIGTERM then SIGKILL when it goes.
class Child {
 public:
  Child(const std::string& path, const std::vector<std::string>& args,
        const std::filesystem::path& log) {
    std::vector<std::string> all{path};
    all.insert(all.end(), args.begin(), args.end());
    const pid_t parent = getpid();
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != parent) _exit(127);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, 2);
        close(fd);
      }
      // Only stdio goes along: the bench's DDS sockets, inherited, would be shared with the
      // child and swallow discovery traffic meant for the bench.
      close_range(3, ~0U, 0);
      std::vector<char*> argv;
      for (auto& a : all) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool exited() {
    if (pid_ <= 0) return true;
    int st = 0;
    if (waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      return true;
    }
    return false;
  }
  void signal(int sig) const {
    if (pid_ > 0) kill(pid_, sig);
  }
  void stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!exited()) {
      if (std::chrono::steady_clock::now() > deadline) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
        pid_ = -1;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

 private:
  pid_t pid_ = -1;
};

struct Command {
  std::uint8_t kind = 0;
  std::int64_t at_ns = 0;
  double az_deg = 0, el_deg = 0;
  std::vector<zenith_acu_TrackPoint> points;
};

/// The commands a trajectory becomes: point-to for fixed directions and steps, a program track
/// for everything that moves.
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
      if (row.el_deg < kMinTableElevationDeg) continue;
      track.points.push_back({to_ns(row.t_s), row.az_deg, row.el_deg});
    }
    if (track.points.size() >= 2) out.push_back(std::move(track));
  }
  return out;
}

Eigen::Vector3d vec(const double (&v)[3]) { return {v[0], v[1], v[2]}; }
double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

struct Collected {
  std::vector<zenith_acu_AcuTelemetry> telemetry;
  std::vector<plant::TruthSample> truth;
  std::vector<can::TimedFrame> frames;
};

const plant::TruthSample* truth_at(const std::vector<plant::TruthSample>& truth, std::int64_t t) {
  const auto it =
      std::lower_bound(truth.begin(), truth.end(), t,
                       [](const plant::TruthSample& s, std::int64_t x) { return s.t_ns < x; });
  return (it != truth.end() && it->t_ns == t) ? &*it : nullptr;
}

struct PointingStats {
  double rms = kNaN, p95 = kNaN, max = kNaN, estimation_rms = kNaN;
  std::vector<std::pair<std::int64_t, double>> series;  ///< (t, error)
};

PointingStats pointing(const Collected& d, std::int64_t from, std::int64_t to) {
  PointingStats s;
  std::vector<double> errors;
  double sum = 0, est_sum = 0;
  int est_n = 0;
  for (const auto& t : d.telemetry) {
    if (t.t_ns < from || t.t_ns >= to) continue;
    if (t.state != zenith_acu_kStateHolding && t.state != zenith_acu_kStateTracking) continue;
    const auto* tr = truth_at(d.truth, t.t_ns);
    if (tr == nullptr) continue;
    const double e = angle_deg(vec(tr->boresight_base), vec(t.commanded_boresight));
    errors.push_back(e);
    s.series.push_back({t.t_ns, e});
    sum += e * e;
    if (t.beta_estimate_valid) {
      const double ee = angle_deg(vec(tr->boresight_base), vec(t.beta_estimate));
      est_sum += ee * ee;
      ++est_n;
    }
  }
  if (!errors.empty()) {
    s.rms = std::sqrt(sum / static_cast<double>(errors.size()));
    s.p95 = quantile(errors, 0.95);
    s.max = *std::max_element(errors.begin(), errors.end());
  }
  if (est_n > 0) s.estimation_rms = std::sqrt(est_sum / est_n);
  return s;
}

std::map<std::string, double> metrics_of(const TestCase& c, const Collected& d, std::int64_t from,
                                         std::int64_t to) {
  std::map<std::string, double> m;
  const PointingStats p = pointing(d, from, to);
  m["pointing_error_rms_deg"] = p.rms;
  m["pointing_error_p95_deg"] = p.p95;
  m["pointing_error_max_deg"] = p.max;
  m["estimation_error_rms_deg"] = p.estimation_rms;
  // Settled: the error stays below 0.02° from then on, counted from the last command.
  std::int64_t last_command = to_ns(c.start_s);
  for (const auto& cmd : commands_for(c)) last_command = std::max(last_command, cmd.at_ns);
  std::int64_t last_above = last_command;
  for (const auto& [t, e] : pointing(d, last_command, to).series) {
    if (e > 0.02) last_above = t;
  }
  m["settle_time_s"] = static_cast<double>(last_above - last_command) * 1e-9;
  // Telemetry: every cycle once, seq without gaps.
  if (!d.telemetry.empty()) {
    m["telemetry_lost"] = static_cast<double>(d.telemetry.back().seq + 1 - d.telemetry.size());
    m["deadline_misses"] =
        static_cast<double>(d.telemetry.back().overruns + d.telemetry.back().skipped_cycles);
  }
  // SYNC period from the bus, after the start-up second.
  std::vector<double> jitter_us;
  std::int64_t previous = -1;
  for (const auto& f : d.frames) {
    if (f.frame.id != 0x080) continue;
    if (previous >= 0 && f.t_ns > 1 * kS) {
      jitter_us.push_back(std::abs(static_cast<double>(f.t_ns - previous - 10 * kMs)) * 1e-3);
    }
    previous = f.t_ns;
  }
  m["sync_jitter_p99_us"] = quantile(jitter_us, 0.99);
  m["sync_jitter_max_us"] =
      jitter_us.empty() ? kNaN : *std::max_element(jitter_us.begin(), jitter_us.end());
  // Faults: from the first fault's start to the ACU's detection and to a safe state.
  if (!c.faults.empty()) {
    const std::int64_t at = to_ns(c.faults.front().at_s);
    m["fault_detect_ms"] = kNaN;
    m["safe_state_ms"] = kNaN;
    for (const auto& t : d.telemetry) {
      if (t.t_ns < at) continue;
      if (std::isnan(m["fault_detect_ms"]) && t.faults != 0) {
        m["fault_detect_ms"] = static_cast<double>(t.t_ns - at) * 1e-6;
      }
      const bool drives_off =
          t.drive_state[0] != 5 && t.drive_state[1] != 5 && t.drive_state[2] != 5;
      const bool safe = t.reaction == 1 || drives_off;  // hold (frozen targets) or all stopped
      if (std::isnan(m["safe_state_ms"]) && t.faults != 0 && safe) {
        m["safe_state_ms"] = static_cast<double>(t.t_ns - at) * 1e-6;
      }
    }
  }
  return m;
}

/// The case's evidence in its run folder: the bus traffic (candump -L), the controller's
/// telemetry and the plant's truth as CSV.
void write_artifacts(const std::filesystem::path& dir, const Collected& d) {
  {
    can::LogWriter log(dir / "bus.log");
    for (const auto& f : d.frames) log.write(f.t_ns, "zenith0", f.frame);
  }
  std::ofstream tel(dir / "telemetry.csv");
  tel << "seq,t_s,state,mode,commanded_az_deg,commanded_el_deg,cmd_x,cmd_y,cmd_z,est_x,est_y,est_z,"
         "est_valid,error_norm_deg,target1_rad,target2_rad,target3_rad,alpha1_rad,alpha2_rad,"
         "alpha3_rad,beta1_rad,beta2_rad,beta3_rad,faults,reaction,compute_ns,input_wait_ns\n";
  for (const auto& t : d.telemetry) {
    tel << fmt::format(
        "{},{:.3f},{},{},{:.6f},{:.6f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{},{:.6f},{:.9f},"
        "{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{:.9f},{},{},{},{}\n",
        t.seq, static_cast<double>(t.t_ns) * 1e-9, t.state, t.mode, t.commanded_az_deg,
        t.commanded_el_deg, t.commanded_boresight[0], t.commanded_boresight[1],
        t.commanded_boresight[2], t.beta_estimate[0], t.beta_estimate[1], t.beta_estimate[2],
        t.beta_estimate_valid ? 1 : 0, t.pointing_error_norm_deg, t.target_rad[0], t.target_rad[1],
        t.target_rad[2], t.alpha_rad[0], t.alpha_rad[1], t.alpha_rad[2], t.beta_rad[0],
        t.beta_rad[1], t.beta_rad[2], t.faults, t.reaction, t.compute_ns, t.input_wait_ns);
  }
  std::ofstream truth(dir / "truth.csv");
  truth << "seq,t_s,x,y,z,az_deg,el_deg,alpha1_rad,alpha2_rad,alpha3_rad,beta1_rad,beta2_rad,"
           "beta3_rad,active_faults\n";
  for (const auto& p : d.truth) {
    truth << fmt::format(
        "{},{:.3f},{:.9f},{:.9f},{:.9f},{:.6f},{:.6f},{:.9f},{:.9f},{:.9f},{:.9f},"
        "{:.9f},{:.9f},{}\n",
        p.seq, static_cast<double>(p.t_ns) * 1e-9, p.boresight_base[0], p.boresight_base[1],
        p.boresight_base[2], p.boresight_az_deg, p.boresight_el_deg, p.alpha_rad[0], p.alpha_rad[1],
        p.alpha_rad[2], p.beta_rad[0], p.beta_rad[1], p.beta_rad[2], p.active_faults);
  }
}

class Session {
 public:
  Session(const TestCase& c, const RunOptions& o)
      : participant_(o.dds_domain),
        daemon_(o.canbus_path, true),
        control_(daemon_.socket_path()),
        command_writer_(dds::make_writer(participant_, zenith_acu_AcuCommand_desc,
                                         ctl::kAcuCommandTopic, dds::reliable_stream_qos().get())),
        telemetry_(participant_, zenith_acu_AcuTelemetry_desc, ctl::kAcuTelemetryTopic,
                   dds::reliable_stream_qos().get()),
        acks_(participant_, zenith_acu_AcuCommandAck_desc, ctl::kAcuAckTopic,
              dds::reliable_stream_qos().get()),
        truth_(participant_, zenith_plant_PlantTruth_desc, plant::kTruthTopic,
               dds::reliable_stream_qos().get()),
        // The controller and the plant wait for readers of all their topics before they join.
        status_(participant_, zenith_acu_AcuStatus_desc, ctl::kAcuStatusTopic,
                dds::latest_state_qos().get()),
        events_(participant_, zenith_plant_PlantEvent_desc, plant::kEventTopic,
                dds::reliable_stream_qos().get()) {
    std::filesystem::create_directories(o.out_dir);
    std::ofstream(o.out_dir / "plant.yaml") << plant_config_yaml(c);
    const std::string acu_yaml = controller_config_yaml(c);
    if (!acu_yaml.empty()) std::ofstream(o.out_dir / "acu.yaml") << acu_yaml;
    can::BusOptions bo;
    bo.client_name = "test";
    keeper_ = std::make_unique<can::sim::SimBus>(daemon_.socket_path(), bo);
    const std::string domain = std::to_string(o.dds_domain);
    plant_ = std::make_unique<Child>(
        o.plant_path,
        std::vector<std::string>{"--bus", daemon_.uri(), "--config",
                                 (o.out_dir / "plant.yaml").string(), "--dds-domain", domain,
                                 "--wait-for-truth-readers", "1"},
        o.out_dir / "plant.stderr");
    std::vector<std::string> acu_args{
        "--bus",
        daemon_.uri(),
        "--dds-domain",
        domain,
        "--wait-for-readers",
        "1",
        "--no-lock-memory",
        "--mode",
        c.controller_mode == ControllerMode::kJoint ? "joint" : "workspace"};
    if (!acu_yaml.empty()) {
      acu_args.push_back("--config");
      acu_args.push_back((o.out_dir / "acu.yaml").string());
    }
    acu_ = std::make_unique<Child>(o.controller_path, acu_args, o.out_dir / "controller.stderr");
    control_.start(3);
    wait_for_participants();
  }

  ~Session() {
    if (acu_) {
      acu_->signal(SIGTERM);
      for (int i = 0; i < 1000 && !acu_->exited(); ++i) run_for(10 * kMs);
      acu_.reset();
    }
    keeper_.reset();
    plant_.reset();
  }

  void wait_for_participants() {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    for (;;) {
      int n = 0;
      for (const auto& cl : control_.statistics().clients) {
        n += (cl.name == "plant" || cl.name == "acu" || cl.name == "test") ? 1 : 0;
      }
      if (n == 3) return;
      if (plant_->exited())
        throw std::runtime_error("zenith-plant exited at start (see plant.stderr)");
      if (acu_->exited())
        throw std::runtime_error("the controller exited at start (see controller.stderr)");
      if (std::chrono::steady_clock::now() > deadline) {
        throw std::runtime_error("the plant and the controller did not join the bus within 30 s");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  std::int64_t now() { return keeper_->clock().now_ns(); }
  void run_until(std::int64_t t) {
    can::TimedFrame f;
    for (;;) {
      const auto st = keeper_->receive(f, t);
      if (st == can::BusStatus::kOk) {
        data_.frames.push_back(f);
        continue;
      }
      if (st == can::BusStatus::kTimeout) return;
      throw std::runtime_error("the bus ended");
    }
  }
  void run_for(std::int64_t dt) { run_until(now() + dt); }

  /// Sends and waits for the first acknowledgement (the clock is held meanwhile).
  void send(const Command& c) {
    if (!dds::wait_for_matches(command_writer_.get(), 1, std::chrono::seconds(10))) {
      throw std::runtime_error("the controller reads no commands");
    }
    zenith_acu_AcuCommand s{};
    s.seq = ++seq_;
    s.kind = c.kind;
    s.at_ns = c.at_ns;
    s.az_deg = c.az_deg;
    s.el_deg = c.el_deg;
    s.mode = 1;
    std::vector<zenith_acu_TrackPoint> points = c.points;
    s.points._buffer = points.data();
    s.points._length = static_cast<std::uint32_t>(points.size());
    s.points._maximum = s.points._length;
    s.points._release = false;
    dds_write(command_writer_.get(), &s);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    for (;;) {
      acks_.take(ack_log_);
      for (const auto& a : ack_log_) {
        if (a.command_seq != s.seq) continue;
        if (a.result == zenith_acu_kAckRejected) {
          throw std::runtime_error(fmt::format("the controller rejected command {} at {:.3f} s: {}",
                                               s.seq, static_cast<double>(c.at_ns) * 1e-9,
                                               a.reason));
        }
        return;
      }
      if (std::chrono::steady_clock::now() > deadline)
        throw std::runtime_error("no acknowledgement");
      acks_.wait(std::chrono::milliseconds(20));
    }
  }

  Collected& finish() {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    const std::int64_t end = now();
    for (;;) {
      telemetry_.take(data_.telemetry, 1'000'000);
      truth_.take(data_.truth, 1'000'000);
      const bool t_ok = !data_.telemetry.empty() && data_.telemetry.back().t_ns + 20 * kMs >= end;
      // The controller still produces SYNC, so the plant has published up to the last cycle.
      const bool p_ok = !data_.truth.empty() && data_.truth.back().t_ns + 20 * kMs >= end;
      if ((t_ok && p_ok) || std::chrono::steady_clock::now() > deadline) break;
      telemetry_.wait(std::chrono::milliseconds(20));
    }
    return data_;
  }

 private:
  dds::Participant participant_;
  can::sim::DaemonProcess daemon_;
  can::sim::SimBusControl control_;
  dds::Entity command_writer_;
  dds::Reader<zenith_acu_AcuTelemetry> telemetry_;
  dds::Reader<zenith_acu_AcuCommandAck> acks_;
  dds::Reader<plant::TruthSample> truth_;
  dds::Reader<zenith_acu_AcuStatus> status_;
  dds::Reader<plant::TruthEvent> events_;
  std::unique_ptr<can::sim::SimBus> keeper_;
  std::unique_ptr<Child> plant_, acu_;
  std::vector<zenith_acu_AcuCommandAck> ack_log_;
  Collected data_;
  std::uint64_t seq_ = 0;
};

}  // namespace

const char* to_string(Verdict v) noexcept {
  switch (v) {
    case Verdict::kPass:
      return "pass";
    case Verdict::kFail:
      return "fail";
    case Verdict::kError:
      return "error";
  }
  return "?";
}

CaseOutcome run_case(const TestCase& c, const RunOptions& o) {
  CaseOutcome out;
  out.name = c.name;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (c.time != TimeMode::kVirtual)
      throw std::runtime_error("real-time cases need the timing runner (issue 7)");
    // A DDS domain no other run on this machine uses while this case runs.
    const dds::DomainLease lease;
    RunOptions leased = o;
    if (leased.dds_domain == 0) leased.dds_domain = lease.id();
    Session s(c, leased);
    // Commands go out at mid-cycle instants, while the controller waits for its next deadline,
    // each before its time (docs/acu.md, "Lockstep").
    for (const Command& cmd : commands_for(c)) {
      const std::int64_t send_at = std::max<std::int64_t>(s.now(), cmd.at_ns - 95 * kMs);
      s.run_until(send_at - send_at % (10 * kMs) + 5 * kMs);
      s.send(cmd);
    }
    s.run_until(to_ns(c.duration_s));
    const Collected& d = s.finish();
    write_artifacts(o.out_dir, d);
    out.metrics = metrics_of(c, d, 0, to_ns(c.duration_s));
    bool all = true;
    for (const Criterion& cr : c.criteria) {
      CriterionResult r;
      r.metric = cr.metric;
      r.bound = cr.bound == Criterion::Bound::kMax ? "max" : "min";
      r.limit = cr.value;
      const auto m = cr.window ? metrics_of(c, d, to_ns(cr.window->from_s), to_ns(cr.window->to_s))
                               : out.metrics;
      const auto it = m.find(cr.metric);
      r.value = it == m.end() ? kNaN : it->second;
      r.available = std::isfinite(r.value);
      r.passed = r.available &&
                 (cr.bound == Criterion::Bound::kMax ? r.value <= cr.value : r.value >= cr.value);
      all = all && r.passed;
      out.criteria.push_back(r);
    }
    out.verdict = all ? Verdict::kPass : Verdict::kFail;
  } catch (const std::exception& e) {
    out.verdict = Verdict::kError;
    out.error = e.what();
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace zenith::bench
