// The plant's DDS side: ground truth every truth period, events on change, and run-time fault
// commands from the bench. publish() and event() are called from the plant's loop: they copy into
// AsyncWriter rings and never block or allocate; sequence numbers are assigned here, so a reader
// sees any gap.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "plant_truth.h"
#include "tools/dds/async_writer.hpp"
#include "tools/dds/entity.hpp"

namespace zenith::plant {

inline constexpr const char* kTruthTopic = "zenith/plant/truth";
inline constexpr const char* kEventTopic = "zenith/plant/event";
inline constexpr const char* kFaultCommandTopic = "zenith/plant/fault_command";

using PlantTruth = zenith_plant_PlantTruth;
using PlantEvent = zenith_plant_PlantEvent;
using PlantFaultCommand = zenith_plant_PlantFaultCommand;

struct TruthPublisherStats {
  dds::AsyncWriterStats truth, events;
};

class TruthPublisher {
 public:
  /// Throws dds::DdsError. `ring_samples`: truth samples that may queue before publish() refuses.
  TruthPublisher(dds_domainid_t domain, std::size_t ring_samples = 8192);
  ~TruthPublisher();

  /// Sets truth.seq and truth.events_published, then queues it.
  bool publish(PlantTruth& truth) noexcept;
  /// Queues an event; strings are truncated to their IDL bounds.
  bool event(std::int64_t t_ns, std::string_view kind, std::string_view target,
             std::string_view fault, std::string_view detail, double value) noexcept;

  /// Fault commands that arrived since the last call (not for the 10 ms path: it allocates).
  std::vector<PlantFaultCommand> take_fault_commands();

  /// Waits until everything queued reached every reader (or the timeout passed).
  bool flush(std::chrono::milliseconds timeout);
  TruthPublisherStats stats() const noexcept;
  std::uint64_t truth_published() const noexcept { return truth_seq_; }
  std::uint64_t events_published() const noexcept { return event_seq_; }

 private:
  dds::Participant participant_;
  dds::Entity truth_writer_, event_writer_;
  dds::Reader<PlantFaultCommand> commands_;
  std::unique_ptr<dds::AsyncWriter<PlantTruth>> truth_;
  std::unique_ptr<dds::AsyncWriter<PlantEvent>> events_;
  std::uint64_t truth_seq_ = 0, event_seq_ = 0;
};

/// Copies `text` into a fixed char array, truncating, always terminated.
template <std::size_t N>
void copy_bounded(char (&dst)[N], std::string_view text) noexcept {
  const std::size_t n = text.size() < N - 1 ? text.size() : N - 1;
  for (std::size_t i = 0; i < n; ++i) dst[i] = text[i];
  dst[n] = '\0';
}

}  // namespace zenith::plant
