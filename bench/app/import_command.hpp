// `zenith-bench import LOG --out CASE.yaml`: a recorded log becomes a test case (issue 8 §2).
#pragma once

#include <string>

namespace zenith::bench {

/// Writes CASE.yaml and its ephemeris CASE.csv beside it. Exit status 0, or 2 for an
/// unreadable log or an unwritable output (message on stderr).
/// `interface`: only the frames of that interface of the log (empty: all).
int import_command(const std::string& log, const std::string& out_case,
                   const std::string& interface = {});

}  // namespace zenith::bench
