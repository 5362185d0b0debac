// `zenith-bench import LOG --out CASE.yaml [--force]`: a recorded log becomes a test case.
#pragma once

#include <string>

namespace zenith::bench {

struct ImportOptions {
  std::string log;
  std::string out_case;   ///< CASE.yaml; its ephemeris is CASE.csv beside it
  std::string interface;  ///< only the frames of that interface of the log (empty: all)
  bool force = false;     ///< replace an existing CASE.yaml or CASE.csv
};

/// Writes CASE.yaml and its ephemeris CASE.csv beside it, each by a rename from a private
/// folder beside them once the case loads. Exit status 0, or 2 (message on stderr, nothing
/// written) for an unreadable log, a log with none of the plant's nodes, a case that does not
/// load, an existing file without `force`, or an unwritable output.
int import_command(const ImportOptions& options);

}  // namespace zenith::bench
