// The readers of the sections of zenith-acu's YAML file (acu_config.hpp). Each reads one
// top-level entry into the defaults it is given. Private to zenith_acu_config.
#pragma once

#include "controller/config/acu_config.hpp"
#include "controller/config/yaml_fields.hpp"

namespace zenith::ctl::acu_yaml {

void read_canopen(const Fields& f, const Entry& section, canopen::MasterConfig& out);
/// `mode` is LoopConfig::initial_mode; the cycle comes from loop.cycle_ms (read_loop).
void read_control(const Fields& f, const Entry& section, ControlConfig& out, ControlMode& mode);
/// tracking: the mode by name, the rest from the table (tracking_params.hpp).
void read_tracking(const Fields& f, const Entry& section, tracking::TrackingConfig& out);
void read_supervision(const Fields& f, const Entry& section, SupervisionConfig& out);
/// Also sets control_cycle_ns: the control law runs at the loop's cycle.
void read_loop(const Fields& f, const Entry& section, LoopConfig& out,
               std::int64_t& control_cycle_ns);

}  // namespace zenith::ctl::acu_yaml
