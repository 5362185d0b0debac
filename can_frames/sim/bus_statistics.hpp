// Statistics of the built-in bus as a control connection reads them (SimBusControl).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace zenith::can::sim {

/// Statistics of the built-in bus, from a control connection.
struct SimBusStatistics {
  struct PerId {
    std::uint32_t id;
    std::uint64_t frames, bits, dropped;
  };
  struct PerClient {
    std::string name;
    std::uint64_t sent, received, dropped, overruns;
  };
  std::vector<PerId> ids;
  std::vector<PerClient> clients;
  std::int64_t busy_ns = 0;
  std::int64_t elapsed_ns = 0;
  std::uint64_t dropped = 0;
  std::int64_t now_ns = 0;
  double load() const {
    return elapsed_ns > 0 ? static_cast<double>(busy_ns) / static_cast<double>(elapsed_ns) : 0.0;
  }
};

}  // namespace zenith::can::sim
