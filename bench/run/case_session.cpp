#include "bench/run/case_session.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "bench/cases/case_bounds.hpp"
#include "bench/run/huge_pages.hpp"
#include "bench/run/interrupt.hpp"
#include "bench/run/placement.hpp"
#include "can_frames/bus/real_time_clock.hpp"
#include "can_frames/sim/frame_timing.hpp"
#include "tools/dds/contract/topics.hpp"

namespace zenith::bench {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kS = 1'000'000'000;
// Virtual time: the recorder looks at its stop flag at least this often. Its queue (8192
// frames) cannot overflow meanwhile: the bus wakes it when the queue is half full. Each of its
// wake-ups holds time for everybody (a 100 ms chunk cost a 640 s pass 6400 of them).
constexpr std::int64_t kRecordChunkNs = 10'000 * kMs;
// A long run says how far it has come this often (wall time).
constexpr auto kProgressPeriod = std::chrono::seconds(60);
// Virtual time: how often the DDS thread takes truth and telemetry out of the readers (wall
// time). Samples left in a reader until the end grow its cache by 85 MB per 640 s pass, page by
// page, in Cyclone's receive thread; taken while the run goes, their memory is reused.
constexpr auto kVirtualDdsTakePeriod = std::chrono::milliseconds(20);
using std::chrono::steady_clock;

// What the kernel says a process has locked (VmLck), as the case's notes put it.
std::string locked_memory_text(pid_t pid) {
  std::ifstream status(fmt::format("/proc/{}/status", pid));
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmLck:", 0) != 0) continue;
    const long kib = std::strtol(line.c_str() + 6, nullptr, 10);
    return kib > 0 ? fmt::format("locked (VmLck {} kB of mappings)", kib)
                   : std::string("refused (VmLck 0 kB: no permission, or a sanitizer build)");
  }
  return "unknown (no /proc status)";
}

}  // namespace

CaseSession::CaseSession(const TestCase& c, const SessionOptions& o)
    : case_(c),
      options_(o),
      progress_(c.name, c.duration_s, kProgressPeriod),
      virtual_(o.time == TimeMode::kVirtual),
      participant_(o.dds_domain),
      commands_(participant_),
      telemetry_(dds::contract::make_typed_reader(participant_, dds::contract::kAcuTelemetry)),
      truth_(dds::contract::make_typed_reader(participant_, dds::contract::kPlantTruth)),
      status_(dds::contract::make_typed_reader(participant_, dds::contract::kAcuStatus)),
      events_(dds::contract::make_typed_reader(participant_, dds::contract::kPlantEvent)) {
  if (o.bus == "sim") {
    // Real time: the bus daemon locks its memory as the controller does (placement.lock_memory):
    // under memory pressure a page fault stalled it for 20 ms.
    std::vector<std::string> daemon_args;
    if (!virtual_ && c.placement.lock_memory) daemon_args.emplace_back("--lock-memory");
    daemon_ = std::make_unique<can::sim::DaemonProcess>(o.canbus_path, virtual_, daemon_args);
    bus_uri_ = daemon_->uri();
    // Virtual time: nothing moves before the daemon has all three participants, so the plant
    // and the controller start at once, beside the daemon (their exec and set-up took 16 ms
    // after its 8 ms), and join when it is up.
    if (virtual_) {
      spawn_plant();
      spawn_controller();
    }
    control_ = std::make_unique<can::sim::SimBusControl>(daemon_->socket_path());
  } else {
    if (virtual_) throw std::runtime_error("virtual time needs the built-in bus (--bus sim)");
    bus_uri_ = o.bus;
  }
  if (!virtual_ && daemon_) place("bus", daemon_->pid(), c.placement.bus);
  can::BusOptions bo;
  bo.client_name = "test";
  keeper_ = can::open_bus(bus_uri_, bo);
  if (virtual_) {
    // The recorder need not wake for frames: they queue with their timestamps and are read when
    // its deadline (at most kRecordChunkNs away) passes. A wake-up per frame would cost the
    // daemon a round trip for each of them and slow the whole run down several times.
    const can::CanFilter never{0x800, 0x1FFFFFFF};  // no 11-bit identifier matches
    static_cast<can::sim::SimBus&>(*keeper_).set_wake_filters({&never, 1});
  }
  t0_ns_ = virtual_ ? 0 : keeper_->clock().now_ns();
  reserve_record();
  if (virtual_) {
    dds_taker_ = std::jthread([this](const std::stop_token& stop) { dds_take_loop(stop); });
  } else {
    capture_ = std::jthread([this](const std::stop_token& stop) { capture_loop(stop); });
    if (c.load.any()) {
      load_ = std::make_unique<LoadProcesses>(c.load, c.duration_s, o.dds_domain, o.dir);
      notes_.insert(notes_.end(), load_->started().begin(), load_->started().end());
    }
  }
  // Real time: the controller configures the nodes as soon as it starts, so the plant must be
  // up.
  if (!virtual_) {
    spawn_plant();
    wait_for_plant();
    place("plant", plant_->pid(), c.placement.plant);
    if (c.placement.lock_memory) {
      notes_.push_back(fmt::format("memory lock: plant {}", locked_memory_text(plant_->pid())));
      if (daemon_) {
        notes_.push_back(
            fmt::format("memory lock: bus daemon {}", locked_memory_text(daemon_->pid())));
      }
    }
  }
  if (virtual_) {
    finish_controller_start();
  } else {
    start_controller();
  }
  if (c.rotctld) start_rotctld();
  sample_memory(0);
  if (floods_bus()) {
    flood_ = std::make_unique<BusFlood>(bus_uri_, c.load.bus_load, c.load.bus_flood_id, 1'000'000,
                                        bus_bits_);
    notes_.push_back(fmt::format("load: a flooding node keeps the bus at {:.0f} % with id 0x{:03X}",
                                 c.load.bus_load * 100, c.load.bus_flood_id));
  }
}

void CaseSession::reserve_record() {
  // Room for the whole run up front (a decimated record: a sample per every_s; bus_log false:
  // no frame): a vector that doubles while the run goes copies all it holds and unmaps the old
  // block, whose TLB shoot-down interrupts the plant and the controller on the other CPU (a
  // profile of a 200 s pass: page faults and shoot-downs, 5 % of the bench's samples).
  const auto seconds = static_cast<std::size_t>(std::max(0.0, case_.duration_s)) + 5;
  if (case_.record.bus_log) data_.frames.reserve(seconds * kFramesPerSecondReserved);
  telemetry_raw_.reserve(seconds * kept_samples_per_s(case_.record));
  truth_raw_.reserve(seconds * kept_samples_per_s(case_.record));
  data_.record = case_.record;
  if (case_.record.decimates()) {
    const std::int64_t end =
        virtual_ ? t0_ns_ + static_cast<std::int64_t>(std::llround(case_.duration_s * 1e9))
                 : INT64_MAX;
    streams_.emplace(case_.record.every_ns(), t0_ns_, end, options_.truth_period_ns);
  }
  advise_huge_pages(data_.frames);
  advise_huge_pages(telemetry_raw_);
  advise_huge_pages(truth_raw_);
}

void CaseSession::place(const char* who, pid_t pid, const std::optional<ProcessPlacement>& p) {
  if (!p) return;
  const std::string refused = place_process(pid, *p);
  notes_.push_back(fmt::format("placement: {} asked CPUs {} priority {}: {}{}", who,
                               p->cpus.empty() ? "any" : cpu_list_text(p->cpus), p->priority,
                               refused.empty() ? "" : refused + "; running with ",
                               describe_threads(pid)));
}

void CaseSession::begin_shutdown() {
  if (shutdown_begun_) return;
  shutdown_begun_ = true;
  flood_.reset();
  load_.reset();
  shutting_down_ = true;  // what ends now, the bench ends
  station_.reset();
  rotctld_.reset();  // SIGTERM (then SIGKILL)
  if (!acu_ || acu_->exited()) return;
  acu_->signal(SIGTERM);
  if (!virtual_) return;
  // The controller shuts down in virtual time: keep the clock running until it has left the
  // bus. Its DDS goodbyes after that need no clock, and the plant, told to stop then, says its
  // own beside them.
  try {
    for (int i = 0; i < 1000 && !acu_->exited() && controller_on_bus(); ++i)
      run_until(now() + 10 * kMs);
  } catch (const std::exception&) {  // interrupted or the bus ended: stop it below
  }
  if (plant_ && !plant_->exited()) plant_->signal(SIGTERM);
  // The recorder leaves the bus too (the record is taken): the plant, blocked in virtual time,
  // sees its stop request only once time moves on, and a participant that is not blocked holds
  // the clock. Kept on, it held the plant back until the controller had exited.
  left_bus_at_ns_ = bus_now();
  keeper_.reset();
}

CaseSession::~CaseSession() {
  begin_shutdown();
  if (acu_ && !acu_->exited()) acu_->stop();
  for (std::jthread* t : {&capture_, &dds_taker_}) {
    t->request_stop();
    if (t->joinable()) t->join();
  }
  keeper_.reset();
  plant_.reset();
}

std::int64_t CaseSession::bus_now() {
  return keeper_ ? keeper_->clock().now_ns() : left_bus_at_ns_;
}
std::int64_t CaseSession::now() { return bus_now() - t0_ns_; }

std::string CaseSession::ended_children(const char* what) {
  std::string ended;
  const auto last_heard = [&](const auto& samples, const char* of) -> std::string {
    const std::lock_guard<std::mutex> lock(dds_mutex_);
    if (samples.empty()) return fmt::format("; no {} from it", of);
    return fmt::format("; its last {} at {:.3f} s", of,
                       static_cast<double>(samples.back().t_ns - t0_ns_) * 1e-9);
  };
  const auto add = [&](const std::string& who, const std::string& how, const std::string& heard,
                       const char* log) {
    const std::string tail = log_tail(options_.dir / log);
    ended += fmt::format("{}{} ended {} ({}{}); {}: {}", ended.empty() ? "" : "; ", who, what, how,
                         heard, log, tail.empty() ? "(empty)" : tail);
  };
  if (plant_ || acu_) take_dds();
  if (plant_ && plant_->exited()) {
    add("zenith-plant", describe_wait_status(plant_->wait_status()),
        last_heard(truth_raw_, "truth"), "plant.stderr");
  }
  if (acu_ && !acu_killed_ && acu_->exited()) {
    add("the controller", describe_wait_status(acu_->wait_status()),
        last_heard(telemetry_raw_, "telemetry"), "controller.stderr");
  }
  if (daemon_) {
    if (const int st = daemon_->poll_exit(); st >= 0) {
      ended += fmt::format("{}the built-in bus's daemon (zenith-canbus) ended {} ({} {})",
                           ended.empty() ? "" : "; ", what, st >= 128 ? "signal" : "exit status",
                           st >= 128 ? st - 128 : st);
    }
  }
  return ended;
}

void CaseSession::throw_if_exited(const char* what) {
  if (std::string ended = ended_children(what); !ended.empty()) throw ChildEnded(ended);
}

void CaseSession::sample_memory(int instant) {
  const auto put = [&](const char* who, pid_t pid) {
    auto it =
        std::find_if(memory_.begin(), memory_.end(), [&](const auto& m) { return m.first == who; });
    if (it == memory_.end()) it = memory_.insert(memory_.end(), {who, MemoryTrace{}});
    const ProcessMemory m = process_memory(pid);
    (instant == 0 ? it->second.start : instant == 1 ? it->second.warm : it->second.end) = m;
  };
  if (acu_ && !acu_killed_ && !acu_->exited()) put("controller", acu_->pid());
  if (plant_ && !plant_->exited()) put("plant", plant_->pid());
  if (daemon_ && daemon_->pid() > 0) put("bus", daemon_->pid());
  put("bench", 0);
}

void CaseSession::capture_loop(const std::stop_token& stop) {
  can::TimedFrame f;
  while (!stop.stop_requested()) {
    const auto st = keeper_->receive(f, keeper_->clock().now_ns() + 50 * kMs);
    if (st == can::BusStatus::kOk) {
      if ((f.frame.id & 0x780) == 0x700) heartbeats_.fetch_add(1);
      // For the flooding node's top-up only: 50 ns a frame, 91 000 frames a pass.
      if (floods_bus()) bus_bits_.fetch_add(can::sim::frame_bits(f.frame));
      f.t_ns -= t0_ns_;
      if (!case_.record.bus_log) continue;
      const std::lock_guard<std::mutex> lock(frames_mutex_);
      data_.frames.push_back(f);
    } else if (st != can::BusStatus::kTimeout) {
      return;  // the bus ended: run_until notices the processes going
    }
  }
}

void CaseSession::dds_take_loop(const std::stop_token& stop) {
  // A wait that the stop request ends: the session's end does not wait out a period.
  std::mutex m;
  std::condition_variable_any woken;
  std::unique_lock lock(m);
  while (!woken.wait_for(lock, stop, kVirtualDdsTakePeriod, [] { return false; })) {
    if (stop.stop_requested()) return;
    take_dds();
  }
}

void CaseSession::take_dds() {
  const std::lock_guard<std::mutex> lock(dds_mutex_);
  if (!streams_) {
    telemetry_.take(telemetry_raw_, 1'000'000);
    truth_.take(truth_raw_, 1'000'000);
    if (!telemetry_raw_.empty()) newest_telemetry_ns_ = telemetry_raw_.back().t_ns;
    return;
  }
  // Every sample read and counted, only the decimated ones kept.
  telemetry_read_.clear();
  truth_read_.clear();
  telemetry_.take(telemetry_read_, 1'000'000);
  truth_.take(truth_read_, 1'000'000);
  streams_->add_telemetry(telemetry_read_, telemetry_raw_);
  streams_->add_truth(truth_read_, truth_raw_);
  if (!telemetry_read_.empty()) newest_telemetry_ns_ = telemetry_read_.back().t_ns;
}

void CaseSession::run_until(std::int64_t t) {
  if (virtual_) {
    can::TimedFrame f;
    // Fixed per chunk, not moved on with each frame: frames arrive all the time (the queue
    // half full wakes the recorder), and a deadline that moved with them would not come
    // before t, nor the checks below.
    std::int64_t deadline = std::min(t, keeper_->clock().now_ns() + kRecordChunkNs);
    for (;;) {
      if (interrupted()) throw Interrupted();
      const auto st = keeper_->receive(f, deadline);
      if (st == can::BusStatus::kOk) {
        if (case_.record.bus_log) data_.frames.push_back(f);
        continue;
      }
      if (st != can::BusStatus::kTimeout) {
        if (!shutting_down_) throw_if_exited("while the case ran");
        throw std::runtime_error("the bus ended");
      }
      if (!shutting_down_) {
        throw_if_exited("while the case ran");
        warm_memory();
        progress_.report(now());
      }
      if (deadline >= t) break;
      deadline = std::min(t, keeper_->clock().now_ns() + kRecordChunkNs);
    }
    if (const auto lost = keeper_->stats().rx_overruns; lost > 0) {
      throw std::runtime_error(fmt::format("the recorder lost {} frames (queue full)", lost));
    }
    return;
  }
  can::RealTimeClock clock;
  for (;;) {
    if (interrupted()) throw Interrupted();
    throw_if_exited("while the case ran");
    warm_memory();
    progress_.report(now());
    const std::int64_t remaining = t - now();
    if (remaining <= 0) return;
    clock.sleep_until(bus_now() + std::min<std::int64_t>(remaining, 100 * kMs));
    take_dds();  // keep the DDS queues short while time runs
  }
}

void CaseSession::warm_memory() {
  const std::int64_t duration = static_cast<std::int64_t>(case_.duration_s * 1e9);
  const std::int64_t warm_after = std::min(kMemoryWarmNs, duration / 10);
  if (!memory_warm_ && now() >= warm_after) {
    memory_warm_ = true;
    sample_memory(1);
  }
  // A restarted controller warms up again: its own warm sample as long after its start.
  if (controller_warm_at_ns_ >= 0 && now() >= controller_warm_at_ns_) {
    controller_warm_at_ns_ = -1;
    const auto it = std::find_if(memory_.begin(), memory_.end(),
                                 [](const auto& m) { return m.first == "controller"; });
    if (it != memory_.end() && acu_ && !acu_killed_ && !acu_->exited()) {
      it->second.warm = process_memory(acu_->pid());
    }
  }
}

void CaseSession::send(const Command& c) {
  const CommandSender::Answer answer = commands_.send(c, t0_ns_);
  const double at_s = static_cast<double>(c.at_ns) * 1e-9;
  if (!answer.accepted) {
    notes_.push_back(fmt::format("the controller refused the command of {:.3f} s: {}", at_s,
                                 answer.reason.empty() ? "(no reason given)" : answer.reason));
    data_.refused_commands.push_back(c);
    return;
  }
  if (!answer.reason.empty()) {
    notes_.push_back(
        fmt::format("the controller accepted the command of {:.3f} s: {}", at_s, answer.reason));
  }
  data_.commands.push_back(c);
}

void CaseSession::add_bus_faults(const std::vector<Fault>& faults) {
  for (const Fault& f : faults) {
    if (f.site != FaultSite::kBus) continue;
    if (!control_) {
      throw std::runtime_error(
          fmt::format("{}: bus faults need the built-in bus (--bus sim)", case_.source.string()));
    }
    can::sim::FaultRule rule;
    rule.action =
        f.kind == "frame_delay" ? can::sim::FaultAction::kDelay : can::sim::FaultAction::kDrop;
    rule.filter_id = f.filter_id;
    rule.filter_mask = f.filter_mask;
    rule.start_ns = t0_ns_ + static_cast<std::int64_t>(f.at_s * 1e9);
    if (f.duration_s) rule.end_ns = rule.start_ns + static_cast<std::int64_t>(*f.duration_s * 1e9);
    rule.value = static_cast<std::int64_t>(f.delay_ms * 1e6);
    rule.probability_ppm = static_cast<std::uint32_t>(f.probability * 1e6 + 0.5);
    rule.seed = f.seed;
    control_->add_fault(rule);
  }
}

Collected& CaseSession::finish(bool complete_run) {
  if (complete_run) sample_memory(2);
  // A cut-short run takes what has arrived; a complete one waits for the rest in flight.
  const auto deadline = steady_clock::now() + std::chrono::seconds(complete_run ? 10 : 0);
  const std::int64_t end = bus_now();
  const bool acu_alive = acu_ && !acu_->exited();
  // Virtual time: the clock stands at the end, so every sample before it was published; wait
  // for the last of them (the series' own period before the end), not for "about there", and
  // keep none at or after the end: the same record every run. Real time: within 20 ms.
  // A decimated record: the last two samples read, not kept.
  const auto covers_end = [&](const auto& samples, const auto* read) {
    if (read == nullptr && samples.size() < 2) return false;
    const std::int64_t last = read ? read->last_ns() : samples.back().t_ns;
    const std::int64_t before = read ? read->previous_ns() : samples[samples.size() - 2].t_ns;
    if (before < 0) return false;
    return last + (virtual_ ? last - before : 20 * kMs) >= end;
  };
  for (;;) {
    take_dds();
    bool t_ok = false, p_ok = false;
    {
      const std::lock_guard<std::mutex> lock(dds_mutex_);
      t_ok = !acu_alive || covers_end(telemetry_raw_, streams_ ? &streams_->telemetry() : nullptr);
      // The controller still produces SYNC, so the plant has published up to the last cycle.
      p_ok = covers_end(truth_raw_, streams_ ? &streams_->truth() : nullptr);
    }
    if ((t_ok && p_ok) || steady_clock::now() > deadline) break;
    // On the series still short of the end: the other has nothing more to come.
    if (t_ok) {
      truth_.wait(std::chrono::milliseconds(20));
    } else {
      telemetry_.wait(std::chrono::milliseconds(20));
    }
  }
  {
    const std::lock_guard<std::mutex> lock(dds_mutex_);
    if (streams_) {
      streams_->flush(telemetry_raw_, truth_raw_);
      data_.stream = streams_->counts();
    }
    // Moved, not copied: 80 MB for a 640 s pass, and a page fault per 4 KiB of the copy.
    data_.telemetry = std::move(telemetry_raw_);
    data_.truth = std::move(truth_raw_);
    telemetry_raw_.clear();
    truth_raw_.clear();
  }
  if (virtual_) {
    const auto at_or_after_end = [end](const auto& sample) { return sample.t_ns >= end; };
    std::erase_if(data_.telemetry, at_or_after_end);
    std::erase_if(data_.truth, at_or_after_end);
  }
  for (auto& t : data_.telemetry) {
    t.t_ns -= t0_ns_;
    if (t.sync_bus_ns != 0) t.sync_bus_ns -= t0_ns_;  // 0: no SYNC seen, stays 0
  }
  for (auto& t : data_.truth) t.t_ns -= t0_ns_;
  if (!virtual_) {
    if (load_) {
      if (const std::string early = load_->check(); !early.empty()) notes_.push_back(early);
    }
    if (flood_) {
      notes_.push_back(
          fmt::format("load: the flooding node sent {} frames ({} refused by a full "
                      "queue)",
                      flood_->sent(), flood_->refused()));
    }
    flood_.reset();
    load_.reset();
    capture_.request_stop();
    if (capture_.joinable()) capture_.join();
  }
  return data_;
}

}  // namespace zenith::bench
