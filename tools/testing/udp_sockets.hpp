// The UDP sockets of a process as `ss` (iproute2) lists them: a view from outside the process,
// for tests that check that nothing of Zenith's takes traffic from beyond loopback.
#pragma once

#include <sys/types.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace zenith::testing {

/// The local addresses of `pid`'s UDP sockets ("0.0.0.0%lo:7410", "127.0.0.1:50432").
inline std::vector<std::string> udp_sockets_of(pid_t pid) {
  std::vector<std::string> out;
  FILE* pipe = ::popen("ss -Huanp 2>/dev/null", "r");
  if (pipe == nullptr) return out;
  char line[1024];
  const std::string tag = "pid=" + std::to_string(pid) + ",";
  while (std::fgets(line, sizeof(line), pipe) != nullptr) {
    const std::string l = line;
    if (l.find(tag) == std::string::npos) continue;
    std::istringstream fields(l);
    std::string state, recv_q, send_q, local;
    fields >> state >> recv_q >> send_q >> local;
    out.push_back(local);
  }
  ::pclose(pipe);
  return out;
}

/// Bound to a loopback address, or to the loopback device.
inline bool loopback_only(const std::string& local_address) {
  return local_address.rfind("127.", 0) == 0 || local_address.find("%lo:") != std::string::npos ||
         local_address.rfind("[::1]", 0) == 0;
}

}  // namespace zenith::testing
