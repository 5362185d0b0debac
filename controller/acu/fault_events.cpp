#include "controller/acu/fault_events.hpp"

#include "controller/acu/acu_core.hpp"

namespace zenith::ctl {

void FaultWatch::after_cycle(const AcuCore& core, std::uint64_t cycle,
                             FaultEventRing& ring) noexcept {
  const std::uint32_t faults = core.faults();
  const std::uint32_t latched = faults & ~faults_;
  const std::uint32_t cleared = faults_ & ~faults;
  faults_ = faults;
  FaultEvent e;
  e.t_ns = core.sync_ns();
  e.cycle = cycle;
  e.reaction = static_cast<std::uint8_t>(core.reaction());
  if (cleared != 0) {
    e.kind = FaultEventKind::kCleared;
    e.faults = cleared;
    (void)ring.push(e);
  }
  for (unsigned bit = 0; bit < 32; ++bit) {
    const std::uint32_t mask = 1u << bit;
    if ((latched & mask) == 0) continue;
    e.kind = FaultEventKind::kLatched;
    e.faults = mask;
    e.sources = bit < static_cast<unsigned>(kFaultCount)
                    ? core.supervisor().record(static_cast<FaultCode>(bit)).sources
                    : 0;
    e.cob_id = mask == kFaultForeignRpdo ? core.master().foreign_rpdos().last_cob_id : 0;
    (void)ring.push(e);
  }
  // A reset's outcome is known when it stops pending (its reason is provisional until then).
  const bool pending = core.fault_reset_pending();
  if (reset_pending_ && !pending && *core.last_reset_failure() != '\0') {
    e.kind = FaultEventKind::kResetRefused;
    e.faults = faults;
    e.sources = 0;
    e.cob_id = 0;
    e.text = core.last_reset_failure();
    (void)ring.push(e);
  }
  reset_pending_ = pending;
}

void FaultWatch::sync_late(std::int64_t t_ns, std::uint64_t cycle, std::int64_t delay_ns,
                           std::uint64_t count, FaultEventRing& ring) noexcept {
  if (sync_late_logged_ && t_ns - sync_late_logged_ns_ < kSyncLateLogEveryNs) return;
  sync_late_logged_ = true;
  sync_late_logged_ns_ = t_ns;
  FaultEvent e;
  e.kind = FaultEventKind::kSyncLate;
  e.t_ns = t_ns;
  e.cycle = cycle;
  e.value = delay_ns;
  e.count = count;
  (void)ring.push(e);
}

}  // namespace zenith::ctl
