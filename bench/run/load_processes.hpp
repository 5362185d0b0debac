// The load of a real-time case that runs as processes: stress-ng workers (CPU,
// memory, cache) on the chosen CPUs, and DDS traffic from Cyclone DDS's ddsperf (a publisher
// and a subscriber on the case's own domain, loopback only). Started before the controller,
// ended with the object.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench/cases/test_case.hpp"
#include "bench/run/child_process.hpp"

namespace zenith::bench {

std::vector<std::string> stress_ng_args(const Load& load, double duration_s);
std::vector<std::string> ddsperf_args(const Load& load, int dds_domain, double duration_s,
                                      bool publisher);

/// The full path of `name` in PATH, or empty.
std::string find_in_path(const std::string& name);

class LoadProcesses {
 public:
  /// Throws std::runtime_error naming a missing program and its Debian package.
  LoadProcesses(const Load& load, double duration_s, int dds_domain,
                const std::filesystem::path& dir);
  /// One line per process started, for the case's notes.
  const std::vector<std::string>& started() const { return started_; }
  /// Empty while they all run, else which one ended early and how.
  std::string check();

 private:
  std::vector<std::unique_ptr<ChildProcess>> children_;
  std::vector<std::string> names_;
  std::vector<std::string> started_;
};

}  // namespace zenith::bench
