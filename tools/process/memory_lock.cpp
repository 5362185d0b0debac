#include "tools/process/memory_lock.hpp"

#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>

namespace zenith::process {
namespace {

// VmLck of /proc/self/status in KiB: what the kernel really locked.
std::optional<long> locked_kib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmLck:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  }
  return std::nullopt;
}

std::string memlock_limit_text() {
  rlimit limit{};
  if (getrlimit(RLIMIT_MEMLOCK, &limit) != 0) return "unknown";
  if (limit.rlim_cur == RLIM_INFINITY) return "unlimited";
  const auto bytes = static_cast<unsigned long long>(limit.rlim_cur);
  if (bytes % (1024 * 1024) == 0) return std::to_string(bytes / (1024 * 1024)) + " MiB";
  if (bytes % 1024 == 0) return std::to_string(bytes / 1024) + " KiB";
  return std::to_string(bytes) + " B";
}

}  // namespace

std::string errno_text(int err) {
  const char* desc = strerrordesc_np(err);
  const char* name = strerrorname_np(err);
  return std::string(desc ? desc : "unknown error") + " (" +
         (name ? std::string(name) : "errno " + std::to_string(err)) + ")";
}

MemoryLock lock_process_memory() {
  MemoryLock result;
  int rc = -1;
#ifdef MCL_ONFAULT
  rc = mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT);
  const bool on_fault = rc == 0;
  if (rc != 0 && errno == EINVAL) rc = mlockall(MCL_CURRENT | MCL_FUTURE);
#else
  rc = mlockall(MCL_CURRENT | MCL_FUTURE);
  const bool on_fault = false;
#endif
  if (rc != 0) {
    const int err = errno;
    result.refusal = "mlockall: " + errno_text(err);
    if (err == ENOMEM || err == EPERM) {
      result.refusal += "; RLIMIT_MEMLOCK is " + memlock_limit_text() +
                        " and without CAP_IPC_LOCK the whole address space must fit in it "
                        "(raise ulimit -l / LimitMEMLOCK=, or grant CAP_IPC_LOCK)";
    }
    return result;
  }
  if (const std::optional<long> kib = locked_kib(); kib && *kib == 0) {
    result.refusal =
        "mlockall returned success but VmLck is 0 kB, so the call was intercepted "
        "(AddressSanitizer ignores mlockall)";
    return result;
  }
  result.locked = true;
  result.on_fault = on_fault;
  return result;
}

MemoryLock lock_process_memory_or_warn(const char* program, bool quiet) {
  const MemoryLock lock = lock_process_memory();
  if (!lock.locked) {
    std::fprintf(stderr, "%s: warning: memory lock refused: %s\n", program, lock.refusal.c_str());
  } else if (!quiet) {
    std::fprintf(stderr, "%s: memory locked%s\n", program, lock.on_fault ? " (on fault)" : "");
  }
  return lock;
}

}  // namespace zenith::process
