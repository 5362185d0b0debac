// Where a ReceiverNode (the tracking receiver, docs/plant-canopen.md) gets its measurement from:
// the plant's RF model (plant/rf/). The seam between the CANopen device and the physics, as
// EncoderSource is for the encoders.
#pragma once

#include <cstdint>

namespace zenith::plant::canopen {

/// One measurement as the receiver reports it: what its detector averaged over its window,
/// with the receiver's noise, latency and lock state already applied.
struct ReceiverReading {
  double level_dbm = -200.0;  ///< beacon level (0x2100), dBm at the receiver's input
  double cn0_dbhz = 0.0;      ///< estimated carrier to noise density (0x2101), dB-Hz
  bool locked = false;        ///< carrier lock: the level is the beacon's
  bool level_valid = false;   ///< locked for at least one whole averaging window
  bool interference = false;  ///< the detector sees a second carrier in its band
};

struct ReceiverSource {
  virtual ~ReceiverSource() = default;
  /// The measurement reported at transmit_ns (bus clock). Called when the TPDO is transmitted
  /// and when a measurement object is read by SDO. Never allocates or throws.
  virtual ReceiverReading reading_at(std::int64_t transmit_ns) noexcept = 0;
};

}  // namespace zenith::plant::canopen
