// A command to the controller as the bench sends it (tools/dds/contract/acu.idl), in case time.
#pragma once

#include <cstdint>
#include <vector>

#include "acu.h"

namespace zenith::bench {

struct Command {
  std::uint8_t kind = 0;  ///< zenith_acu_kCommand*
  std::int64_t at_ns = 0;
  double az_deg = 0, el_deg = 0;
  std::vector<zenith_acu_TrackPoint> points;  ///< program track, t_ns in case time
  std::uint8_t mode =
      zenith_acu_kModeWorkspace;  ///< a tracking-mode command's zenith_acu_kTracking*
};

}  // namespace zenith::bench
