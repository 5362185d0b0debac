// The HTML report (tools/report/zenith-report) of a results folder, when Python with
// matplotlib is there; a failure is reported, never fatal.
#pragma once

#include <string>

namespace zenith::bench {

void make_report(const std::string& results_dir);

}  // namespace zenith::bench
