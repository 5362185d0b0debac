// The parameters of SupervisionConfig, the supervision: section of zenith-acu's file, declared
// once (tools/config/param_table.hpp): check(SupervisionConfig), the file's reader, its docs
// table and its example come from this table, so a struct built in code meets the range a file
// does.
#pragma once

#include <span>
#include <vector>

#include "controller/supervision/supervisor.hpp"
#include "tools/config/param_table.hpp"

namespace zenith::ctl::params {

using namespace config::params;  // the table mechanism

std::span<const Param<SupervisionConfig>> supervision_params();
std::vector<DocRow> supervision_rows(const SupervisionConfig& s);

}  // namespace zenith::ctl::params
