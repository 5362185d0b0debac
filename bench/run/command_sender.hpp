// The bench's side of the controller's command topic (tools/dds/contract/acu.idl): writes commands
// with their times moved onto the bus clock and waits for each one's first acknowledgement
// (accepted or rejected at once by the controller's command thread), or for its final one
// (applied or refused when its time came).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "acu.h"
#include "bench/run/command.hpp"
#include "tools/dds/entity.hpp"
#include "tools/dds/participant.hpp"

namespace zenith::bench {

class CommandSender {
 public:
  explicit CommandSender(dds::Participant& participant);

  /// The controller's answer to a command.
  struct Answer {
    bool accepted = false;
    std::string reason;  ///< why it refused, or what it said when it accepted (may be empty)
  };

  /// Sends `command` with its times plus `offset_ns`; returns the controller's answer (a
  /// refusal is the controller's verdict on the command, judged by the case). Throws
  /// std::runtime_error when the controller reads no commands or does not acknowledge it within
  /// 10 s, and Interrupted when the bench is interrupted.
  Answer send(const Command& command, std::int64_t offset_ns);

  /// Writes `sample` as it is, under the next sequence number (which it returns), once a
  /// controller reads commands. Throws as send.
  std::uint64_t write(zenith_acu_AcuCommand sample);
  /// The first acknowledgement of command `seq`, whatever it says, or with `final` the applied
  /// or refused one (a rejection is final too). Throws as send.
  zenith_acu_AcuCommandAck wait_ack(std::uint64_t seq, bool final = false);

  /// A controller (re)starts: the next command waits until the reader of this new one has
  /// matched. The dead one's reader stays matched until its DDS lease runs out, and a command
  /// written meanwhile would reach only it.
  void expect_new_reader();

  /// Waits (wall time, at most `timeout`) until no controller reads commands: after a kill,
  /// until the dead one's DDS lease has run out. True when it came to that.
  bool wait_until_unmatched(std::chrono::milliseconds timeout);

 private:
  dds::Entity writer_;
  dds::Reader<zenith_acu_AcuCommandAck> acks_;
  std::vector<zenith_acu_AcuCommandAck> log_;
  std::uint64_t seq_ = 0;
  std::uint32_t readers_needed_ = 1;  ///< matches ever made (total_count) before a send
};

}  // namespace zenith::bench
