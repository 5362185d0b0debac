// Everything zenith-acu is configured with, from one YAML file (or the defaults, which match
// zenith-plant's defaults: node ids, encoder resolution, drive scaling). Its sections:
//
//   canopen:      the master (controller/canopen/master_config.hpp): node ids, scaling,
//                 start-up values and timeouts
//   control:      the control law (controller/control/control_config.hpp): mode, limits, gains,
//                 site alignment, stow
//   tracking:     the tracking modes (controller/tracking/tracking_config.hpp); absent: program
//                 track alone
//   supervision:  the safety rules (controller/supervision/supervisor.hpp)
//   loop:         the 10 ms loop: real-time scheduling, input window, start-up behaviour
//   calibration:  a calibration.yaml (docs/calibration.md), relative to this file's folder:
//                 the mount as built for the β estimate, and its site alignment, which
//                 replaces control.alignment
//
// The schema, with every key, unit and default: docs/acu-config.md. Errors name file, line and
// field (config::ConfigError).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "controller/canopen/master_config.hpp"
#include "controller/control/control_config.hpp"
#include "controller/supervision/supervisor.hpp"
#include "controller/tracking/tracking_config.hpp"

namespace zenith::ctl {

/// How the process runs its loop thread. Scheduling requests that the machine refuses are
/// warned about and the loop runs without them (realtime_setup.hpp).
struct LoopConfig {
  /// SYNC period; must equal control.cycle_ns (the file's loop.cycle_ms sets both).
  std::int64_t cycle_ns = 10'000'000;
  /// After SYNC the loop waits for the drives' TPDOs of that SYNC, at most this long, before it
  /// computes with what it has (a missing TPDO is then a missing sample, counted).
  std::int64_t input_window_ns = 3'000'000;
  int rt_priority = 0;      ///< SCHED_FIFO priority of the loop thread, 1..99; 0: normal policy
  std::vector<int> cpus;    ///< CPU affinity of the loop thread; empty: any
  bool lock_memory = true;  ///< mlockall and prefaulted stack and heap
  /// Enable the drives and hold the current pointing as soon as the network is up. False: stay
  /// in standby (drives disabled) until a motion command.
  bool enable_on_start = true;
  ControlMode initial_mode = ControlMode::kWorkspace;
  /// After a stop request (SIGTERM): time allowed for disabling the drives before exiting.
  std::int64_t shutdown_timeout_ns = 5'000'000'000;
  std::size_t telemetry_ring_samples = 4096;  ///< telemetry that may queue for DDS
};

struct AcuConfig {
  std::string source = "<defaults>";  ///< the file it came from
  canopen::MasterConfig canopen;
  ControlConfig control;
  tracking::TrackingConfig tracking;
  SupervisionConfig supervision;
  LoopConfig loop;
  std::filesystem::path calibration_path;  ///< empty: the patent's estimator, nominal mount
  std::string calibration_summary;         ///< what the calibration gave, for the log
};

/// Reads the calibration at `path` into `config` (control.calibrated_geometry and
/// control.alignment), checked against control.geometry. Throws config::ConfigError naming
/// the calibration file, line and field.
void apply_calibration(AcuConfig& config, const std::filesystem::path& path);

/// The defaults (match zenith-plant's defaults).
AcuConfig default_acu_config();
/// Empty when usable, else a message naming the field ("loop.input_window_ns: ...").
std::string validate(const AcuConfig& config);
/// Throws config::ConfigError naming file, line and field; validate()'s findings included.
AcuConfig load_acu_config(const std::filesystem::path& path);
AcuConfig parse_acu_config_string(const std::string& yaml_text, const std::string& source_name);

}  // namespace zenith::ctl
