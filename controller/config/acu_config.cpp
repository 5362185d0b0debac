#include "controller/config/acu_config.hpp"

#include <fmt/format.h>

#include "controller/calibration/calibration_file.hpp"
#include "controller/config/acu_params.hpp"
#include "controller/config/acu_sections.hpp"
#include "controller/config/canopen_params.hpp"
#include "controller/mutation/mutant.hpp"

namespace zenith::ctl {
namespace acu_yaml {

void read_supervision(const Fields& f, const Entry& section, SupervisionConfig& s) {
  f.read(section, f.params(params::supervision_params(), s));
}

namespace {

void read_cpus(const Fields& f, const Entry& section, std::vector<int>& cpus) {
  const YamlReader& r = f.reader();
  const auto items = r.list(section.value, section.loc);
  cpus.clear();
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto cpu = static_cast<int>(r.integer(items[i].value, items[i].loc, 0, 1023));
    for (std::size_t k = 0; k < i; ++k) {
      if (cpus[k] == cpu) {
        r.fail(items[i].loc,
               fmt::format("CPU {} is listed twice (also {})", cpu, items[k].loc.path));
      }
    }
    cpus.push_back(cpu);
  }
}

}  // namespace

void read_loop(const Fields& f, const Entry& section, LoopConfig& l,
               std::int64_t& control_cycle_ns) {
  const YamlReader& r = f.reader();
  std::vector<Fields::Field> fields = f.params(params::loop_params(), l);
  fields.insert(fields.begin() + params::kLoopCpusIndex, f.section("cpus", read_cpus, l.cpus));
  const auto given = f.read(section, fields);
  control_cycle_ns = l.cycle_ns;
  // The window ends before the next SYNC, or the loop would compute after it.
  if (l.input_window_ns >= l.cycle_ns) {
    r.fail(loc_of(given, {"input_window_ms", "cycle_ms"}, section.loc),
           fmt::format("input_window_ms ({} ms) must be shorter than cycle_ms ({} ms)",
                       static_cast<double>(l.input_window_ns) * 1e-6,
                       static_cast<double>(l.cycle_ns) * 1e-6));
  }
}

}  // namespace acu_yaml

namespace {

std::string validate_loop(const LoopConfig& l, std::int64_t control_cycle_ns) {
  if (l.cycle_ns <= 0) return fmt::format("loop.cycle_ns: expected > 0, got {}", l.cycle_ns);
  if (l.cycle_ns != control_cycle_ns) {
    return fmt::format("loop.cycle_ns: {} differs from control.cycle_ns ({})", l.cycle_ns,
                       control_cycle_ns);
  }
  if (l.input_window_ns <= 0 || l.input_window_ns >= l.cycle_ns) {
    return fmt::format("loop.input_window_ns: expected > 0 and < cycle_ns ({}), got {}", l.cycle_ns,
                       l.input_window_ns);
  }
  if (l.rt_priority < 0 || l.rt_priority > 99) {
    return fmt::format("loop.rt_priority: expected 0..99, got {}", l.rt_priority);
  }
  for (std::size_t i = 0; i < l.cpus.size(); ++i) {
    if (l.cpus[i] < 0 || l.cpus[i] > 1023) {
      return fmt::format("loop.cpus[{}]: expected 0..1023, got {}", i, l.cpus[i]);
    }
    for (std::size_t k = 0; k < i; ++k) {
      if (l.cpus[k] == l.cpus[i]) {
        return fmt::format("loop.cpus[{}]: CPU {} is also cpus[{}]", i, l.cpus[i], k);
      }
    }
  }
  if (l.initial_mode != ControlMode::kJoint && l.initial_mode != ControlMode::kWorkspace) {
    return "loop.initial_mode: not a ControlMode";
  }
  if (l.shutdown_timeout_ns <= 0) {
    return fmt::format("loop.shutdown_timeout_ns: expected > 0, got {}", l.shutdown_timeout_ns);
  }
  if (l.telemetry_ring_samples == 0) return "loop.telemetry_ring_samples: expected > 0, got 0";
  return {};
}

AcuConfig from_yaml(const YAML::Node& root, const std::string& source) {
  using acu_yaml::Entry;
  using acu_yaml::Fields;
  const config::YamlReader r(source);
  if (!root.IsNull() && !root.IsMap()) r.expected(root, {1, "<root>"}, "a mapping");
  AcuConfig c = default_acu_config();
  c.source = source;
  const Fields f(r);
  f.read(
      Entry{"", root, {1, ""}, 1},
      {f.section("canopen", acu_yaml::read_canopen, c.canopen),
       Fields::custom(
           "control",
           [&](const Entry& e) { acu_yaml::read_control(f, e, c.control, c.loop.initial_mode); }),
       f.section("tracking", acu_yaml::read_tracking, c.tracking),
       f.section("supervision", acu_yaml::read_supervision, c.supervision),
       Fields::custom(
           "loop", [&](const Entry& e) { acu_yaml::read_loop(f, e, c.loop, c.control.cycle_ns); }),
       Fields::custom("calibration", [&](const Entry& e) {
         const std::filesystem::path file = r.string(e.value, e.loc);
         // Relative to the configuration's own folder, as a user writes it beside it.
         const std::filesystem::path folder = std::filesystem::path(source).parent_path();
         c.calibration_path = file.is_relative() && !folder.empty() ? folder / file : file;
       })});
  // After the control section: the calibration is checked against its geometry.
  if (!c.calibration_path.empty()) apply_calibration(c, c.calibration_path);
  // What the sections cannot check alone (e.g. the integral gain against the cycle).
  if (const std::string problem = validate(c); !problem.empty()) {
    throw config::ConfigError(fmt::format("{}: {}", source, problem));
  }
  return c;
}

}  // namespace

AcuConfig default_acu_config() { return AcuConfig{}; }

void apply_calibration(AcuConfig& config, const std::filesystem::path& path) {
  const calibration::Calibration cal = calibration::read_calibration(path, config.control.geometry);
  config.calibration_path = path;
  config.control.calibrated_geometry = cal.model.geometry;
  if (mutant_active(Mutant::kCalibrationSign)) {
    config.control.calibrated_geometry->boresight_offset_rad *= -1.0;
  }
  config.control.alignment = cal.model.alignment;
  config.calibration_summary = calibration::describe(cal);
}

std::string validate(const AcuConfig& c) {
  if (const std::string e = canopen::validate(c.canopen); !e.empty()) return "canopen: " + e;
  if (const std::string e = params::check_canopen_ranges(c.canopen); !e.empty()) {
    return "canopen: " + e;
  }
  if (const std::string e = validate(c.control); !e.empty()) return "control: " + e;
  if (std::string e = tracking::validate(c.tracking); !e.empty()) return e;
  if (c.tracking.mode != tracking::TrackingMode::kProgram && !c.canopen.receiver.expected) {
    return "tracking.mode: " + std::string(tracking::to_string(c.tracking.mode)) +
           " needs the tracking receiver (canopen.receiver.expected: true)";
  }
  if (const std::string e = check(c.supervision); !e.empty()) return "supervision: " + e;
  if (std::string e = validate_loop(c.loop, c.control.cycle_ns); !e.empty()) return e;
  return params::check_ranges(params::loop_params(), c.loop, "loop.");
}

AcuConfig load_acu_config(const std::filesystem::path& path) {
  return from_yaml(config::load_yaml_file(path), path.string());
}

AcuConfig parse_acu_config_string(const std::string& yaml_text, const std::string& source_name) {
  return from_yaml(config::load_yaml_text(yaml_text, source_name), source_name);
}

}  // namespace zenith::ctl
