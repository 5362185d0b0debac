#include "can_frames/frames/can_config.hpp"

#include <fmt/format.h>

namespace zenith::can {

std::string validate(const CanConfig& config) {
  if (std::string error = validate(config.nodes); !error.empty()) return "nodes." + error;
  for (int i = 0; i < kLegCount; ++i) {
    if (std::string error = validate(config.encoders[i]); !error.empty()) {
      return fmt::format("encoders[{}].{}", i, error);
    }
  }
  if (std::string error = validate(config.drive); !error.empty()) return "drive." + error;
  return {};
}

}  // namespace zenith::can
