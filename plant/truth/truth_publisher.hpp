// The plant's DDS side: ground truth every truth period, events on change, and run-time fault
// commands from the bench. publish() and event() are called from the plant's loop: they copy into
// AsyncWriter rings and never block or allocate; sequence numbers are assigned here, so a reader
// sees any gap.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "tools/dds/async_writer.hpp"
#include "tools/dds/bounded_string.hpp"
#include "tools/dds/contract/topics.hpp"
#include "tools/dds/entity.hpp"

namespace zenith::plant {

// The DDS contract's topics and sample types (tools/dds/contract/topics.hpp), by their role here.
inline constexpr const char* kTruthTopic = dds::contract::kPlantTruth.name;
inline constexpr const char* kEventTopic = dds::contract::kPlantEvent.name;
inline constexpr const char* kFaultCommandTopic = dds::contract::kPlantFaultCommand.name;
using TruthSample = dds::contract::PlantTruthSample;
using TruthEvent = dds::contract::PlantEventSample;
using FaultCommandSample = dds::contract::PlantFaultCommandSample;

struct TruthPublisherStats {
  dds::AsyncWriterStats truth, events;
};

class TruthPublisher {
 public:
  /// Throws dds::DdsError. `ring_samples`: truth samples that may queue before publish() refuses.
  /// `batch`: truth samples per wake-up of the writer thread (dds::AsyncWriter's wake_batch).
  TruthPublisher(dds_domainid_t domain, std::size_t ring_samples = 8192, std::size_t batch = 1);
  ~TruthPublisher();

  /// Sets truth.seq and truth.events_published, then queues it.
  bool publish(TruthSample& truth) noexcept;
  /// Queues an event; strings are truncated to their IDL bounds.
  bool event(std::int64_t t_ns, std::string_view kind, std::string_view target,
             std::string_view fault, std::string_view detail, double value) noexcept;

  /// Fault commands that arrived since the last call (not for the 10 ms path: it allocates).
  std::vector<FaultCommandSample> take_fault_commands();

  /// Waits until `count` readers matched both the truth and the event topic (so that nothing
  /// published from now on is missed). False on timeout or once `stop` returns true.
  bool wait_for_readers(int count, std::chrono::milliseconds timeout,
                        dds::StopCheck stop = nullptr);

  /// Waits until everything queued reached every reader (or the timeout passed).
  bool flush(std::chrono::milliseconds timeout);
  /// The end of the streams (dds::AsyncWriter::finish), both within `timeout`: what could not be
  /// delivered by then is abandoned and counted. True when everything was acknowledged.
  bool finish(std::chrono::milliseconds timeout);
  TruthPublisherStats stats() const noexcept;
  std::uint64_t truth_published() const noexcept { return truth_seq_; }
  std::uint64_t events_published() const noexcept { return event_seq_; }

 private:
  dds::Participant participant_;
  dds::Entity truth_writer_, event_writer_;
  dds::Reader<FaultCommandSample> commands_;
  std::unique_ptr<dds::AsyncWriter<TruthSample>> truth_;
  std::unique_ptr<dds::AsyncWriter<TruthEvent>> events_;
  std::uint64_t truth_seq_ = 0, event_seq_ = 0;
};

using dds::copy_bounded;

}  // namespace zenith::plant
