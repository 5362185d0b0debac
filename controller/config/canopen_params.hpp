// The parameters of the canopen: section of zenith-acu's file, declared once
// (tools/config/param_table.hpp): the reader, validate(AcuConfig), the docs table and the
// example file come from these tables. The keys that are lists or choices (node ids, the encoders'
// list or mapping, the angle range, the node fault reaction) are read by canopen_section.cpp;
// their docs rows are here too. Private to zenith_acu_config.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "controller/canopen/master_config.hpp"
#include "tools/config/param_table.hpp"

namespace zenith::ctl::params {

using namespace config::params;  // the table mechanism

/// Node ids of the drives and encoders.
inline constexpr std::int64_t kMinNodeId = 1;
inline constexpr std::int64_t kMaxNodeId = 127;

std::span<const Param<can::EncoderScaling>> encoder_params();
std::span<const Param<can::DriveScaling>> drive_scaling_params();
std::span<const Param<canopen::SdoTiming>> sdo_params();
std::span<const Param<canopen::StartupConfig>> startup_params();
std::span<const Param<canopen::CycleConfig>> cycle_params();
std::span<const Param<canopen::DriveCommanderConfig>> drive_commander_params();
std::span<const Param<canopen::ShutdownConfig>> shutdown_params();
std::span<const Param<canopen::ReceiverLinkConfig>> receiver_params();

/// Every row of the section, keys below canopen: ("startup.sdo.retries").
std::vector<DocRow> canopen_rows(const canopen::MasterConfig& m);
/// The problem of the first value of `m` out of its table's range ("startup.retries: ..."),
/// else empty.
std::string check_canopen_ranges(const canopen::MasterConfig& m);

}  // namespace zenith::ctl::params
