#include "bench/run/case_artifacts.hpp"

#include <sched.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <iterator>
#include <limits>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>

#include "bench/run/atomic_file.hpp"
#include "bench/run/fixed_format.hpp"
#include "can_frames/log/log_writer.hpp"

namespace zenith::bench {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

namespace {

// The rows of a CSV file, formatted into memory and written in large pieces: a row's many
// small writes through stdio cost more than its formatting. flush() at the end: what is left
// when it is not called (a write failed) goes with the file, which is not committed.
class RowBuffer {
 public:
  explicit RowBuffer(AtomicFile& file) : file_(file) {}
  void add(std::string_view text) { buf_.append(text); }
  /// Fields, each followed by a comma: integers as "{}" writes them, Fixed as "{:.Nf}" does
  /// (bench/run/fixed_format.hpp: fmt's own fixed precision took most of the writing).
  template <typename... Fields>
  void fields_each_then_comma(const Fields&... fields) {
    ((put(fields), buf_.push_back(',')), ...);
  }
  /// Fields separated by commas, none after the last.
  template <typename First, typename... Rest>
  void fields(const First& first, const Rest&... rest) {
    put(first);
    ((buf_.push_back(','), put(rest)), ...);
  }
  void end_row() {
    buf_.push_back('\n');
    if (buf_.size() >= kFlushBytes) flush();
  }
  void flush() {
    file_.write(std::string_view(buf_.data(), buf_.size()));
    buf_.clear();
  }

 private:
  void put(const Fixed& f) {
    if (!fits_fixed(f.value, f.precision)) {
      fmt::format_to(fmt::appender(buf_), "{}", f);  // fmt's own, through the formatter
      return;
    }
    const std::size_t at = buf_.size();
    buf_.resize(at + 48);
    char* end = write_fixed(buf_.data() + at, f.value, f.precision);
    buf_.resize(static_cast<std::size_t>(end - buf_.data()));
  }
  template <typename I>
  void put(I value) {
    static_assert(std::is_integral_v<I> && !std::is_same_v<I, bool> && !std::is_same_v<I, char>,
                  "a column is an integer (as \"{}\" writes it) or a Fixed");
    using Wide = std::conditional_t<std::is_signed_v<I>, long long, unsigned long long>;
    const fmt::format_int text(static_cast<Wide>(value));
    buf_.append(text.data(), text.data() + text.size());
  }

  static constexpr std::size_t kFlushBytes = 256 * 1024;
  AtomicFile& file_;
  fmt::memory_buffer buf_;
};

// truth.csv's receiver columns, after every other: empty without a receiver.
void add_receiver_columns(RowBuffer& row, const zenith_plant_ReceiverTruth& r) {
  if (!r.present) {
    row.add(",,,,,,,,");
    return;
  }
  row.fields(Fixed{r.beacon_az_deg, 6}, Fixed{r.beacon_el_deg, 6}, Fixed{r.off_axis_deg, 6},
             Fixed{r.gain_db, 4}, Fixed{r.fade_db, 4}, Fixed{r.level_dbm, 4}, Fixed{r.cn0_dbhz, 4},
             r.locked ? 1 : 0, r.interference ? 1 : 0);
}

// telemetry.csv's tracking columns: the controller's tracker and receiver (0 without a
// receiver), its offsets on the sky (cross-elevation, elevation); then the β its estimate is
// made of, carried to the SYNC; then the estimate as a site direction. Each group after the
// ones before it, so older columns keep their places.
void add_tracking_columns(RowBuffer& row, const zenith_acu_AcuTelemetry& t) {
  row.fields(t.tracking_mode, t.tracking_state, Fixed{t.receiver_level_dbm, 2},
             Fixed{t.receiver_cn0_dbhz, 2}, t.receiver_locked ? 1 : 0,
             Fixed{t.tracking_offset_xel_deg, 6}, Fixed{t.tracking_offset_el_deg, 6},
             Fixed{t.tracking_correction_xel_deg, 6}, Fixed{t.tracking_correction_el_deg, 6},
             t.tracking_estimates, Fixed{t.beta_at_sync_rad[0], 9}, Fixed{t.beta_at_sync_rad[1], 9},
             Fixed{t.beta_at_sync_rad[2], 9}, Fixed{t.estimated_az_deg, 6},
             Fixed{t.estimated_el_deg, 6});
}

// station.csv: what the bench as a station sent zenith-rotctld and was answered, in order. A
// probe's line is cut to 40 characters (one is 1100 bytes long).
void write_station_csv(const std::filesystem::path& path, const std::vector<StationExchange>& x) {
  AtomicFile out(path);
  out.write("t_s,kind,line,az_deg,el_deg,rprt,expected_rprt\n");
  for (const StationExchange& e : x) {
    const char* kind = e.kind == StationExchange::Kind::kSetPos   ? "set_pos"
                       : e.kind == StationExchange::Kind::kGetPos ? "get_pos"
                                                                  : "probe";
    std::string line = e.line.substr(0, 40);
    std::replace(line.begin(), line.end(), ',', ' ');
    fmt::print(out.file(), "{:.3f},{},{},{:.6f},{:.6f},{},{}\n", static_cast<double>(e.t_ns) * 1e-9,
               kind, line, e.az_deg, e.el_deg, e.rprt, e.expected_rprt);
  }
  out.commit();
}

void write_bus_log(const std::filesystem::path& dir, const Collected& d) {
  if (!d.record.bus_log) {
    std::filesystem::remove(dir / "bus.log");  // none kept: no older run's log left to mislead
    return;
  }
  AtomicFile file(dir / "bus.log");
  {
    can::LogWriter log(file.file());
    for (const auto& f : d.frames) log.write(f.t_ns, "zenith0", f.frame);
  }
  file.commit();
}

void write_telemetry(const std::filesystem::path& dir, const Collected& d) {
  AtomicFile tel(dir / "telemetry.csv");
  tel.write(
      "seq,t_s,state,mode,commanded_az_deg,commanded_el_deg,cmd_x,cmd_y,cmd_z,est_x,est_y,est_z,"
      "est_valid,error_norm_deg,target1_rad,target2_rad,target3_rad,alpha1_rad,alpha2_rad,"
      "alpha3_rad,beta1_rad,beta2_rad,beta3_rad,faults,reaction,compute_ns,input_wait_ns,"
      "wake_latency_ns,beta_age_ns,sync_bus_s,acu_sync_bus_s,page_faults,tracking_mode,"
      "tracking_state,receiver_level_dbm,receiver_cn0_dbhz,receiver_locked,"
      "tracking_offset_xel_deg,tracking_offset_el_deg,tracking_correction_xel_deg,"
      "tracking_correction_el_deg,tracking_estimates,beta1_sync_rad,beta2_sync_rad,"
      "beta3_sync_rad,est_az_deg,est_el_deg\n");
  // The bus time of the SYNC each cycle sent, as the bench's recorder saw it (empty: lost), and
  // as the controller stamped it (empty: it did not see it on the bus).
  const std::vector<std::int64_t> sync = sync_bus_times(d);
  {
    RowBuffer row(tel);
    for (std::size_t i = 0; i < d.telemetry.size(); ++i) {
      const auto& t = d.telemetry[i];
      row.fields_each_then_comma(
          t.seq, Fixed{static_cast<double>(t.t_ns) * 1e-9, 3}, t.state, t.mode,
          Fixed{t.commanded_az_deg, 6}, Fixed{t.commanded_el_deg, 6},
          Fixed{t.commanded_boresight[0], 9}, Fixed{t.commanded_boresight[1], 9},
          Fixed{t.commanded_boresight[2], 9}, Fixed{t.beta_estimate[0], 9},
          Fixed{t.beta_estimate[1], 9}, Fixed{t.beta_estimate[2], 9}, t.beta_estimate_valid ? 1 : 0,
          Fixed{t.pointing_error_norm_deg, 6}, Fixed{t.target_rad[0], 9}, Fixed{t.target_rad[1], 9},
          Fixed{t.target_rad[2], 9}, Fixed{t.alpha_rad[0], 9}, Fixed{t.alpha_rad[1], 9},
          Fixed{t.alpha_rad[2], 9}, Fixed{t.beta_rad[0], 9}, Fixed{t.beta_rad[1], 9},
          Fixed{t.beta_rad[2], 9}, t.faults, t.reaction, t.compute_ns, t.input_wait_ns,
          t.wake_latency_ns, t.beta_age_ns);
      if (sync[i] >= 0) row.fields(Fixed{static_cast<double>(sync[i]) * 1e-9, 6});
      row.add(",");
      if (t.sync_bus_ns != 0) row.fields(Fixed{static_cast<double>(t.sync_bus_ns) * 1e-9, 6});
      row.add(",");
      row.fields_each_then_comma(t.page_faults);
      add_tracking_columns(row, t);
      row.end_row();
    }
    row.flush();
  }
  tel.commit();
}

void write_truth(const std::filesystem::path& dir, const Collected& d, const TargetOracle& target) {
  AtomicFile truth(dir / "truth.csv");
  truth.write(
      "seq,t_s,x,y,z,az_deg,el_deg,site_x,site_y,site_z,site_az_deg,site_el_deg,"
      "target_az_deg,target_el_deg,pointing_error_deg,alpha1_rad,alpha2_rad,alpha3_rad,"
      "beta1_rad,beta2_rad,beta3_rad,active_faults,beacon_az_deg,beacon_el_deg,off_axis_deg,"
      "rx_gain_db,rx_fade_db,rx_level_dbm,rx_cn0_dbhz,rx_locked,rx_interference\n");
  {
    RowBuffer row(truth);
    for (const auto& p : d.truth) {
      // The target and the error as the metrics see them; nan before the trajectory starts.
      double target_az_deg = kNaN, target_el_deg = kNaN, error_deg = kNaN;
      if (const auto want = target.target_at(p.t_ns)) {
        const SiteDeg wanted = site_deg(*want);
        target_az_deg = wanted.az_deg;
        target_el_deg = wanted.el_deg;
        error_deg = angle_between_deg(site_boresight(p), *want);
      }
      row.fields_each_then_comma(
          p.seq, Fixed{static_cast<double>(p.t_ns) * 1e-9, 6}, Fixed{p.boresight_base[0], 9},
          Fixed{p.boresight_base[1], 9}, Fixed{p.boresight_base[2], 9},
          Fixed{p.boresight_az_deg, 6}, Fixed{p.boresight_el_deg, 6}, Fixed{p.boresight_site[0], 9},
          Fixed{p.boresight_site[1], 9}, Fixed{p.boresight_site[2], 9}, Fixed{p.site_az_deg, 6},
          Fixed{p.site_el_deg, 6}, Fixed{target_az_deg, 6}, Fixed{target_el_deg, 6},
          Fixed{error_deg, 9}, Fixed{p.alpha_rad[0], 9}, Fixed{p.alpha_rad[1], 9},
          Fixed{p.alpha_rad[2], 9}, Fixed{p.beta_rad[0], 9}, Fixed{p.beta_rad[1], 9},
          Fixed{p.beta_rad[2], 9}, p.active_faults);
      add_receiver_columns(row, p.receiver);
      row.end_row();
    }
    row.flush();
  }
  truth.commit();
}

// More than one CPU for this thread (the case's slot, inherited by the threads it starts).
bool cpus_to_spare() {
  cpu_set_t set;
  CPU_ZERO(&set);
  return ::sched_getaffinity(0, sizeof(set), &set) == 0 && CPU_COUNT(&set) > 1;
}

void write_all(const std::filesystem::path& dir, const Collected& d, const TargetOracle& target) {
  // Three files, each formatted on a thread of its own where the case has CPUs to spare: on
  // two CPUs beside the judging, a draw of a 70 s pass is written in 43-47 ms instead of
  // 53-57 ms. On one CPU the threads would only take turns with the judging (which then took
  // 85 ms instead of 50). The futures are joined on every path (their destructors wait); get()
  // hands on a writer's error.
  const auto policy = cpus_to_spare() ? std::launch::async : std::launch::deferred;
  std::future<void> bus_log = std::async(policy, [&] { write_bus_log(dir, d); });
  std::future<void> truth = std::async(policy, [&] { write_truth(dir, d, target); });
  write_telemetry(dir, d);
  bus_log.get();  // deferred: written here, one after the other
  truth.get();
  if (!d.station.empty()) write_station_csv(dir / "station.csv", d.station);
}

}  // namespace

void write_artifacts(const std::filesystem::path& dir, const Collected& d,
                     const TargetOracle& target) {
  try {
    write_all(dir, d, target);
  } catch (const std::system_error& e) {  // fmt's own write error: say where
    throw WriteError(fmt::format("cannot write the record in {}: {}", dir.string(), e.what()));
  }
}

}  // namespace zenith::bench
