// The parameters of the supervision: and loop: sections of zenith-acu's file, declared once
// (tools/config/param_table.hpp): the reader, validate(AcuConfig), the docs table and the
// example file come from these tables. Private to zenith_acu_config.
#pragma once

#include <span>
#include <vector>

#include "controller/config/acu_config.hpp"
#include "controller/supervision/supervision_params.hpp"
#include "tools/config/param_table.hpp"

namespace zenith::ctl::params {

using namespace config::params;  // the table mechanism

/// All of loop: but `cpus`, a list (read_loop), which comes after `rt_priority`.
std::span<const Param<LoopConfig>> loop_params();
inline constexpr std::size_t kLoopCpusIndex = 3;

std::vector<DocRow> loop_rows(const LoopConfig& l);

}  // namespace zenith::ctl::params
