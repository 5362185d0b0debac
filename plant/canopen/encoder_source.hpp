// Where an EncoderNode gets its position from: the plant's sensor model.
#pragma once

#include <cstdint>

namespace zenith::plant::canopen {

struct EncoderSource {
  virtual ~EncoderSource() = default;
  /// The position the encoder reads at transmit_ns (bus clock): counts at the encoder's physical
  /// resolution (EncoderConfig::physical_counts_per_rev), single-turn, 0 .. resolution - 1.
  /// Called when a TPDO is transmitted and when 0x6004 is read by SDO.
  virtual std::uint32_t position_counts(std::int64_t transmit_ns) noexcept = 0;
};

}  // namespace zenith::plant::canopen
