#include "bench/run/process_memory.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace zenith::bench {

ProcessMemory process_memory(pid_t pid) {
  ProcessMemory m;
  std::ifstream status(pid == 0 ? std::string("/proc/self/status")
                                : fmt::format("/proc/{}/status", pid));
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) m.rss_kib = std::strtoll(line.c_str() + 6, nullptr, 10);
    if (line.rfind("VmHWM:", 0) == 0) m.peak_kib = std::strtoll(line.c_str() + 6, nullptr, 10);
  }
  return m;
}

}  // namespace zenith::bench
