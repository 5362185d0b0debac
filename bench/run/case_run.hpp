// Running one test case in virtual time: a private bus (zenith-canbus), zenith-plant and the
// controller under test as child processes (argument vectors, never a shell; they get SIGTERM if
// the bench dies), the bench as the third bus participant holding the clock while it commands
// the controller over DDS, then the metrics and the verdict (issue 6 §2, §4).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bench/cases/test_case.hpp"

namespace zenith::bench {

struct RunOptions {
  std::string controller_path;  ///< the controller binary under test
  std::string plant_path;
  std::string canbus_path;
  std::filesystem::path out_dir;  ///< the case's private run directory (created)
  int dds_domain = 0;  ///< 0: lease a free one (tools/dds/domain_lease.hpp)
};

struct CriterionResult {
  std::string metric;
  std::string bound;  ///< "max" or "min"
  double limit = 0;
  double value = 0;
  bool passed = false;
  bool available = true;  ///< false: the metric could not be computed in this case
};

enum class Verdict { kPass, kFail, kError };
const char* to_string(Verdict verdict) noexcept;

struct CaseOutcome {
  std::string name;
  Verdict verdict = Verdict::kError;
  std::map<std::string, double> metrics;
  std::vector<CriterionResult> criteria;
  std::string error;  ///< why the case could not run (verdict error)
  double wall_s = 0;
};

/// Runs a virtual-time case. Never throws: set-up failures give verdict error with the reason.
CaseOutcome run_case(const TestCase& test_case, const RunOptions& options);

}  // namespace zenith::bench
