// zenith-acu's DDS side: telemetry every cycle, status on change and command
// acknowledgements from the loop, through non-blocking AsyncWriter rings; commands read,
// decoded and prepared on a thread of their own and handed to the loop through a CommandRing.
//
// The command thread never waits for the loop: it validates against a snapshot the loop
// publishes each cycle (phase, last SYNC, commanded boresight) and acknowledges at once
// (accepted or rejected). That keeps the acknowledgement independent of the bus clock, so a
// bench holding virtual time still gets its answer. The loop acknowledges again when the
// command takes effect (applied, or refused if the state changed meanwhile).
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <thread>

#include "controller/acu/command_decode.hpp"
#include "controller/acu/loop_command.hpp"
#include "tools/dds/async_writer.hpp"
#include "tools/dds/bounded_string.hpp"
#include "tools/dds/contract/topics.hpp"
#include "tools/dds/entity.hpp"

namespace zenith::ctl {

// The DDS contract's sample types and topic names (tools/dds/contract/topics.hpp), as the ACU's
// code and tests name them.
using dds::contract::AcuAckSample;
using dds::contract::AcuCommandSample;
using dds::contract::AcuStatusSample;
using dds::contract::AcuTelemetrySample;
inline constexpr const char* kAcuCommandTopic = dds::contract::kAcuCommand.name;
inline constexpr const char* kAcuAckTopic = dds::contract::kAcuAck.name;
inline constexpr const char* kAcuTelemetryTopic = dds::contract::kAcuTelemetry.name;
inline constexpr const char* kAcuStatusTopic = dds::contract::kAcuStatus.name;

inline constexpr std::size_t kCommandRingSize = 64;
using AcuCommandRing = CommandRing<kCommandRingSize>;

/// What the loop tells the command thread each cycle (lock-free, torn reads are harmless:
/// the values only feed validation, which the loop re-checks when applying).
struct LoopSnapshot {
  std::atomic<std::uint8_t> phase{0};
  std::atomic<std::int64_t> sync_ns{0};
  std::atomic<double> boresight[3] = {0.0, 0.0, 1.0};
  std::atomic<std::uint32_t> faults{0};        ///< AcuStatus.faults: named in a state rejection
  std::atomic<bool> receiver_expected{false};  ///< set once by the loop: tracking modes accepted

  void store(AcuPhase p, std::int64_t t_ns, const Vec3& b, std::uint32_t fault_mask) noexcept;
  CommandContext load(const ControlConfig& control) const noexcept;
};

struct AcuDdsStats {
  dds::AsyncWriterStats telemetry, status, acks;
  std::uint64_t commands_received = 0;
  std::uint64_t commands_rejected = 0;
  std::uint64_t ring_full = 0;
};

class AcuDds {
 public:
  /// Throws dds::DdsError. Starts the command thread, which pushes into `commands`.
  AcuDds(dds_domainid_t domain, const ControlConfig& control, AcuCommandRing& commands,
         const LoopSnapshot& snapshot, std::size_t telemetry_ring_samples,
         std::size_t telemetry_batch = 1);
  ~AcuDds();
  AcuDds(const AcuDds&) = delete;
  AcuDds& operator=(const AcuDds&) = delete;

  // Loop thread: never block, never allocate.
  bool publish_telemetry(AcuTelemetrySample& sample) noexcept;  ///< sets seq
  bool publish_status(AcuStatusSample& sample) noexcept;        ///< sets seq
  /// The applied or refused ack of the command handed over as `arrival`. Held back (and sent
  /// by a later call or publish_telemetry) while the DDS thread has not yet sent that
  /// command's "accepted": the DDS thread hands a command over before it acknowledges it, so
  /// that a sender that lets time run on "accepted" finds the command in the loop's ring.
  bool publish_ack(std::uint64_t arrival, std::uint64_t command_seq, std::uint8_t kind,
                   std::uint8_t result, std::int64_t t_ns, const char* reason) noexcept;

  /// Waits until `count` readers matched telemetry, status and acks. False on timeout or once
  /// `stop` returns true.
  bool wait_for_readers(int count, std::chrono::milliseconds timeout,
                        dds::StopCheck stop = nullptr);
  /// Waits until everything queued reached every reader (or the timeout passed).
  bool flush(std::chrono::milliseconds timeout);
  /// The end of the streams (dds::AsyncWriter::finish), all within `timeout`: what could not be
  /// delivered by then is abandoned and counted. True when everything was acknowledged.
  bool finish(std::chrono::milliseconds timeout);
  AcuDdsStats stats() const noexcept;
  std::uint64_t telemetry_published() const noexcept { return telemetry_seq_; }
  /// The last arrival whose "accepted" the DDS thread has sent and marked sent. A reader can
  /// see that "accepted" a moment before it is marked: until then an "applied" is held back.
  std::uint64_t accepted_through() const noexcept {
    return accepted_through_.load(std::memory_order_acquire);
  }

 private:
  void command_thread() noexcept;
  void handle(const AcuCommandSample& sample);
  AcuAckSample make_ack(std::uint64_t command_seq, std::uint8_t kind, std::uint8_t result,
                        std::int64_t t_ns, std::string_view reason) noexcept;
  void ack_now(std::uint64_t command_seq, std::uint8_t kind, std::uint8_t result, std::int64_t t_ns,
               std::string_view reason) noexcept;
  /// Loop thread: sends the held-back acks whose "accepted" is out, in order.
  void release_held_acks() noexcept;

  struct HeldAck {
    std::uint64_t arrival, command_seq;
    std::uint8_t kind, result;
    std::int64_t t_ns;
    const char* reason;  // static text
  };

  const ControlConfig& control_;
  AcuCommandRing& commands_;
  const LoopSnapshot& snapshot_;
  dds::Participant participant_;
  dds::Entity telemetry_writer_, status_writer_, ack_writer_, command_reader_;
  // Triggered by the destructor: the command thread's wait ends at once instead of at its
  // timeout (which an exit otherwise waited out, the largest part of a case's shutdown).
  dds::Entity stop_guard_;
  std::unique_ptr<dds::AsyncWriter<AcuTelemetrySample>> telemetry_;
  std::unique_ptr<dds::AsyncWriter<AcuStatusSample>> status_;
  std::unique_ptr<dds::AsyncWriter<AcuAckSample>> acks_;
  std::uint64_t telemetry_seq_ = 0, status_seq_ = 0;
  std::atomic<std::uint64_t> ack_seq_{0};
  std::atomic<std::uint64_t> received_{0}, rejected_{0}, ring_full_{0};
  std::uint64_t arrivals_ = 0;                      // DDS thread: commands handed over
  std::atomic<std::uint64_t> accepted_through_{0};  // the last arrival whose "accepted" is out
  static constexpr std::size_t kHeldMax = 64;       // the loop's pending commands at most
  std::array<HeldAck, kHeldMax> held_{};            // loop thread only
  std::size_t held_count_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace zenith::ctl
