#include "bench/run/placement.hpp"

#include <fmt/format.h>
#include <sched.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

namespace zenith::bench {
namespace {

std::vector<pid_t> threads_of(pid_t pid) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(fmt::format("/proc/{}/task", pid), ec)) {
    out.push_back(static_cast<pid_t>(std::stol(e.path().filename().string())));
  }
  return out;
}

}  // namespace

std::string cpu_list_text(const std::vector<int>& cpus) {
  std::string s;
  for (const int c : cpus) {
    if (!s.empty()) s += ',';
    s += std::to_string(c);
  }
  return s;
}

std::string place_process(pid_t pid, const ProcessPlacement& p) {
  std::set<std::string> refused;
  const auto threads = threads_of(pid);
  if (threads.empty()) return fmt::format("process {} has no threads (it exited)", pid);
  for (const pid_t tid : threads) {
    if (!p.cpus.empty()) {
      cpu_set_t set;
      CPU_ZERO(&set);
      for (const int c : p.cpus) CPU_SET(c, &set);
      if (sched_setaffinity(tid, sizeof(set), &set) != 0) {
        refused.insert(
            fmt::format("CPUs {} refused: {}", cpu_list_text(p.cpus), std::strerror(errno)));
      }
    }
    if (p.priority > 0) {
      sched_param sp{};
      sp.sched_priority = p.priority;
      if (sched_setscheduler(tid, SCHED_FIFO, &sp) != 0) {
        refused.insert(fmt::format("SCHED_FIFO {} refused: {}", p.priority, std::strerror(errno)));
      }
    }
  }
  std::string out;
  for (const auto& r : refused) out += (out.empty() ? "" : "; ") + r;
  return out;
}

std::string describe_threads(pid_t pid) {
  std::map<std::string, int> kinds;
  std::set<int> cpus;
  const auto threads = threads_of(pid);
  for (const pid_t tid : threads) {
    const int policy = sched_getscheduler(tid);
    sched_param sp{};
    sched_getparam(tid, &sp);
    kinds[policy == SCHED_FIFO ? fmt::format("SCHED_FIFO {}", sp.sched_priority)
          : policy == SCHED_RR ? fmt::format("SCHED_RR {}", sp.sched_priority)
          : policy < 0         ? std::string("gone")
                               : std::string("normal")]++;
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(tid, sizeof(set), &set) == 0) {
      for (int c = 0; c < CPU_SETSIZE; ++c) {
        if (CPU_ISSET(c, &set)) cpus.insert(c);
      }
    }
  }
  std::string k;
  for (const auto& [name, n] : kinds) k += fmt::format("{}{} {}", k.empty() ? "" : ", ", n, name);
  return fmt::format("{} threads: {}; CPUs {}", threads.size(), k,
                     cpu_list_text(std::vector<int>(cpus.begin(), cpus.end())));
}

}  // namespace zenith::bench
