// The QoS Zenith's topics use. Telemetry and truth are reliable and keep every sample (the bench
// reports a gap in sequence numbers as lost data); writers block at most `max_blocking_ms`, which
// only ever happens on an AsyncWriter's thread, never on a 10 ms path.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <memory>

namespace zenith::dds {

struct QosDeleter {
  void operator()(dds_qos_t* qos) const noexcept { dds_delete_qos(qos); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

/// Reliable, keep-all, volatile: every sample of a stream arrives or is counted as lost.
QosPtr reliable_stream_qos(std::int64_t max_blocking_ms = 1000);

/// Reliable, keep-last 1, transient-local: state topics (status on change, acknowledgements)
/// where a late reader wants the newest value.
QosPtr latest_state_qos();

}  // namespace zenith::dds
