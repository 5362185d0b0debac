#include "controller/acu/fault_log.hpp"

#include <fmt/format.h>

#include <chrono>
#include <condition_variable>
#include <mutex>

#include "controller/acu/acu_phase.hpp"
#include "controller/canopen/node_slots.hpp"
#include "controller/supervision/supervisor.hpp"

namespace zenith::ctl {
namespace {

// Which faults name legs and which name nodes in FaultRecord::sources.
bool sources_are_nodes(std::uint32_t bit) noexcept {
  return bit == fault_bit(FaultCode::kHeartbeatLost) || bit == fault_bit(FaultCode::kEmcyError);
}

std::string sources_text(std::uint32_t bit, std::uint8_t sources) {
  if (sources == 0) return {};
  static constexpr const char* kNodes[canopen::kNodeCount] = {"DRIVE1", "DRIVE2", "DRIVE3",
                                                              "ENC1",   "ENC2",   "ENC3"};
  const bool nodes = sources_are_nodes(bit);
  std::string text = nodes ? "node " : "leg ";
  bool first = true;
  for (int i = 0; i < (nodes ? canopen::kNodeCount : kSupervisedLegs); ++i) {
    if ((sources & (1u << i)) == 0) continue;
    if (!first) text += ",";
    first = false;
    text += nodes ? std::string(kNodes[i]) : std::to_string(i + 1);
  }
  return text;
}

std::string faults_text(std::uint32_t mask) {
  char names[160];
  fault_mask_text(mask, names, sizeof(names));
  return names[0] != '\0' ? std::string(names) : std::string("none");
}

std::string_view reaction_text(std::uint8_t reaction) {
  return to_string(static_cast<Reaction>(reaction));
}

}  // namespace

std::string format_fault_event(const FaultEvent& e) {
  const std::string at =
      fmt::format("at {:.9f} s (cycle {})", static_cast<double>(e.t_ns) * 1e-9, e.cycle);
  switch (e.kind) {
    case FaultEventKind::kLatched: {
      std::string cause = faults_text(e.faults);
      std::string detail = sources_text(e.faults, e.sources);
      if (e.faults == kFaultForeignRpdo) {
        detail = fmt::format("COB-ID 0x{:03X}, another node on a drive's RPDO", e.cob_id);
      }
      if (!detail.empty()) cause += " (" + detail + ")";
      return fmt::format("zenith-acu: fault {}: {}, reaction {}", at, cause,
                         reaction_text(e.reaction));
    }
    case FaultEventKind::kCleared:
      return fmt::format("zenith-acu: fault reset {}: cleared {}", at, faults_text(e.faults));
    case FaultEventKind::kResetRefused:
      return fmt::format("zenith-acu: fault reset {} refused: {}; still latched {}, reaction {}",
                         at, e.text, faults_text(e.faults), reaction_text(e.reaction));
    case FaultEventKind::kSyncLate:
      if (e.value < 0) {
        return fmt::format(
            "zenith-acu: SYNC late {}: not on the bus within its cycle; {} late so far "
            "(limit 1 ms after the deadline, TIM-1)",
            at, e.count);
      }
      return fmt::format(
          "zenith-acu: SYNC late {}: on the bus {:.3f} ms after its deadline; {} late so far "
          "(limit 1 ms, TIM-1)",
          at, static_cast<double>(e.value) * 1e-6, e.count);
  }
  return fmt::format("zenith-acu: fault record {} of unknown kind", at);
}

FaultLog::FaultLog(FaultEventRing& ring, std::FILE* out, Mode mode) : ring_(ring), out_(out) {
  if (mode == Mode::kThread)
    thread_ = std::jthread([this](const std::stop_token& stop) { run(stop); });
}

FaultLog::~FaultLog() { stop(); }

void FaultLog::stop() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
  drain();
}

std::size_t FaultLog::drain() {
  std::size_t n = 0;
  FaultEvent e;
  while (ring_.pop(e)) {
    std::fprintf(out_, "%s\n", format_fault_event(e).c_str());
    ++n;
  }
  if (const std::uint64_t lost = ring_.lost(); lost != lost_reported_) {
    std::fprintf(out_, "zenith-acu: %llu fault log records lost (the log fell behind)\n",
                 static_cast<unsigned long long>(lost - lost_reported_));
    lost_reported_ = lost;
    ++n;
  }
  if (n > 0) std::fflush(out_);
  written_.fetch_add(n, std::memory_order_relaxed);
  return n;
}

void FaultLog::run(const std::stop_token& stop) {
  // A wait between drains that stop() ends at once: an exit waits for no poll.
  std::mutex m;
  std::condition_variable_any woken;
  std::unique_lock lock(m);
  while (!stop.stop_requested()) {
    drain();
    woken.wait_for(lock, stop, std::chrono::milliseconds(kPollMs), [] { return false; });
  }
}

}  // namespace zenith::ctl
