// CPU affinity and SCHED_FIFO priority for a running process, set on each of its
// threads, and what its threads really run with: the bench reports what the machine refused
// (no permission, no real-time budget) and carries on with what it could apply.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

#include "bench/cases/test_case.hpp"

namespace zenith::bench {

/// Sets the placement on every thread of `pid`. Empty on success, else what was refused and
/// why ("SCHED_FIFO 80 refused: Operation not permitted").
std::string place_process(pid_t pid, const ProcessPlacement& placement);

/// "5 threads: 1 SCHED_FIFO 80, 4 normal; CPUs 0,1" from /proc and the scheduler.
std::string describe_threads(pid_t pid);

/// "1,3" for {1, 3}.
std::string cpu_list_text(const std::vector<int>& cpus);

}  // namespace zenith::bench
