#include "bench/run/command_sender.hpp"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "bench/run/interrupt.hpp"
#include "tools/dds/contract/topics.hpp"

namespace zenith::bench {

CommandSender::CommandSender(dds::Participant& participant)
    : writer_(dds::contract::make_writer(participant, dds::contract::kAcuCommand)),
      acks_(dds::contract::make_typed_reader(participant, dds::contract::kAcuAck)) {}

CommandSender::Answer CommandSender::send(const Command& c, std::int64_t offset_ns) {
  zenith_acu_AcuCommand s{};
  s.kind = c.kind;
  s.at_ns = c.at_ns + offset_ns;
  s.az_deg = c.az_deg;
  s.el_deg = c.el_deg;
  s.mode = c.mode;  // read by mode and tracking-mode commands only
  std::vector<zenith_acu_TrackPoint> points = c.points;
  for (auto& p : points) p.t_ns += offset_ns;
  s.points._buffer = points.data();
  s.points._length = static_cast<std::uint32_t>(points.size());
  s.points._maximum = s.points._length;
  s.points._release = false;
  const zenith_acu_AcuCommandAck a = wait_ack(write(s));
  return {a.result != zenith_acu_kAckRejected, a.reason};
}

std::uint64_t CommandSender::write(zenith_acu_AcuCommand s) {
  const auto match_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  for (;;) {
    dds_publication_matched_status_t st{};
    dds_get_publication_matched_status(writer_.get(), &st);
    if (st.total_count >= readers_needed_ && st.current_count > 0) break;
    if (interrupted()) throw Interrupted();
    if (std::chrono::steady_clock::now() > match_deadline) {
      throw std::runtime_error(st.total_count < readers_needed_ && st.current_count > 0
                                   ? "the restarted controller reads no commands"
                                   : "the controller reads no commands");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  s.seq = ++seq_;
  if (dds_write(writer_.get(), &s) != DDS_RETCODE_OK) {
    throw std::runtime_error(fmt::format("command {} could not be written", s.seq));
  }
  dds_write_flush(writer_.get());
  return s.seq;
}

zenith_acu_AcuCommandAck CommandSender::wait_ack(std::uint64_t seq, bool final) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  for (;;) {
    acks_.take(log_);
    for (const auto& a : log_) {
      if (a.command_seq != seq) continue;
      const bool is_final = a.result == zenith_acu_kAckApplied ||
                            a.result == zenith_acu_kAckRefused ||
                            a.result == zenith_acu_kAckRejected;
      if (!final || is_final) return a;
    }
    if (interrupted()) throw Interrupted();
    if (std::chrono::steady_clock::now() > deadline) {
      throw std::runtime_error(fmt::format("no {}acknowledgement of command {} within 10 s",
                                           final ? "final " : "", seq));
    }
    acks_.wait(std::chrono::milliseconds(20));
  }
}

bool CommandSender::wait_until_unmatched(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    dds_publication_matched_status_t st{};
    dds_get_publication_matched_status(writer_.get(), &st);
    if (st.current_count == 0) return true;
    if (interrupted()) throw Interrupted();
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void CommandSender::expect_new_reader() {
  dds_publication_matched_status_t st{};
  dds_get_publication_matched_status(writer_.get(), &st);
  readers_needed_ = st.total_count + 1;
}

}  // namespace zenith::bench
