#include "bench/run/load_processes.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "bench/run/placement.hpp"
#include "tools/dds/participant.hpp"

namespace zenith::bench {
namespace {

// Outlive the case a little: the bench ends them, their own timeout is a safety net.
std::string seconds(double duration_s) {
  return std::to_string(static_cast<long>(std::ceil(duration_s)) + 30);
}

}  // namespace

std::string find_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

std::vector<std::string> stress_ng_args(const Load& l, double duration_s) {
  std::vector<std::string> a;
  if (l.cpu_workers > 0) {
    a.insert(a.end(), {"--cpu", std::to_string(l.cpu_workers), "--cpu-load",
                       std::to_string(l.cpu_load_percent)});
  }
  if (l.memory_workers > 0) {
    a.insert(a.end(), {"--vm", std::to_string(l.memory_workers), "--vm-bytes", l.memory_bytes});
  }
  if (l.cache_workers > 0) a.insert(a.end(), {"--cache", std::to_string(l.cache_workers)});
  if (a.empty()) return a;
  if (!l.cpus.empty()) a.insert(a.end(), {"--taskset", cpu_list_text(l.cpus)});
  a.insert(a.end(), {"--timeout", seconds(duration_s) + "s", "--quiet"});
  return a;
}

std::vector<std::string> ddsperf_args(const Load& l, int domain, double duration_s,
                                      bool publisher) {
  std::vector<std::string> a{"-i", std::to_string(domain), "-D", seconds(duration_s)};
  if (publisher) {
    a.insert(a.end(), {"pub", fmt::format("{}Hz", static_cast<long>(std::lround(l.dds_rate_hz))),
                       "size", std::to_string(l.dds_bytes)});
  } else {
    a.push_back("sub");
  }
  return a;
}

LoadProcesses::LoadProcesses(const Load& l, double duration_s, int domain,
                             const std::filesystem::path& dir) {
  const auto start = [&](const std::string& program, const char* package,
                         const std::vector<std::string>& args, const std::string& log,
                         const std::vector<std::string>& env) {
    const std::string path = find_in_path(program);
    if (path.empty()) {
      throw std::runtime_error(fmt::format(
          "{} not found (Debian package {}; tools/setup installs it)", program, package));
    }
    children_.push_back(std::make_unique<ChildProcess>(path, args, dir / log, false, env));
    names_.push_back(program);
    std::string line = program;
    for (const auto& x : args) line += " " + x;
    started_.push_back("load: " + line);
  };
  const std::vector<std::string> stress = stress_ng_args(l, duration_s);
  if (!stress.empty()) start("stress-ng", "stress-ng", stress, "stress-ng.stderr", {});
  if (l.dds_rate_hz > 0) {
    // ddsperf reads CYCLONEDDS_URI: the same loopback-only configuration as every Zenith
    // process; the preloaded shim keeps its sockets on the loopback device as theirs are.
    const std::vector<std::string> env{"CYCLONEDDS_URI=file://" + dds::config_path(),
                                       std::string("LD_PRELOAD=") + ZENITH_LOOPBACK_PRELOAD};
    start("ddsperf", "cyclonedds-tools", ddsperf_args(l, domain, duration_s, false),
          "ddsperf-sub.stderr", env);
    start("ddsperf", "cyclonedds-tools", ddsperf_args(l, domain, duration_s, true),
          "ddsperf-pub.stderr", env);
  }
}

std::string LoadProcesses::check() {
  for (std::size_t i = 0; i < children_.size(); ++i) {
    if (children_[i]->exited()) {
      return fmt::format("load process {} ended early (wait status {}; see its .stderr)", names_[i],
                         children_[i]->wait_status());
    }
  }
  return {};
}

}  // namespace zenith::bench
