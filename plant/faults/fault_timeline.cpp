#include "plant/faults/fault_timeline.hpp"

#include <algorithm>

namespace zenith::plant {
namespace {

// Descending, so that the next transition is at the back: later first; at the same time,
// starts before ends (an end pops first); then higher ids first (lower ids pop first).
bool later(std::int64_t ta, bool sa, std::uint32_t ia, std::int64_t tb, bool sb, std::uint32_t ib) {
  if (ta != tb) return ta > tb;
  if (sa != sb) return sa;  // a start sorts before (pops after) an end
  return ia > ib;
}

}  // namespace

FaultTimeline::FaultTimeline(std::vector<FaultSpec> faults) : faults_(std::move(faults)) {
  active_.assign(faults_.size(), 0);
  pending_.reserve(2 * faults_.size() + 64);
  for (std::uint32_t id = 0; id < faults_.size(); ++id) schedule(id);
}

void FaultTimeline::schedule(std::uint32_t id) {
  const FaultSpec& f = faults_[id];
  auto insert = [&](std::int64_t t, bool start) {
    const Pending p{t, start, id};
    auto it = std::upper_bound(pending_.begin(), pending_.end(), p,
                               [](const Pending& a, const Pending& b) {
                                 return later(a.t_ns, a.start, a.id, b.t_ns, b.start, b.id);
                               });
    pending_.insert(it, p);
  };
  insert(f.start_ns, true);
  if (f.end_ns != kNever) insert(f.end_ns, false);
}

void FaultTimeline::add(FaultSpec fault, std::int64_t now_ns) {
  if (fault.start_ns < now_ns) {
    const std::int64_t length = fault.end_ns == kNever ? kNever : fault.end_ns - fault.start_ns;
    fault.start_ns = now_ns;
    fault.end_ns = length == kNever ? kNever : now_ns + length;
  }
  faults_.push_back(fault);
  active_.push_back(0);
  schedule(static_cast<std::uint32_t>(faults_.size() - 1));
}

std::int64_t FaultTimeline::next_change_ns() const noexcept {
  return pending_.empty() ? kNever : pending_.back().t_ns;
}

bool FaultTimeline::pop_due(std::int64_t now_ns, FaultTransition& out) noexcept {
  if (pending_.empty() || pending_.back().t_ns > now_ns) return false;
  const Pending p = pending_.back();
  pending_.pop_back();
  const auto kind = static_cast<std::size_t>(faults_[p.id].kind);
  if (p.start) {
    active_[p.id] = 1;
    ++active_per_kind_[kind];
  } else {
    active_[p.id] = 0;
    --active_per_kind_[kind];
  }
  out = {p.t_ns, p.start, p.id, &faults_[p.id]};
  return true;
}

std::uint32_t FaultTimeline::active_mask() const noexcept {
  std::uint32_t mask = 0;
  for (std::size_t k = 0; k < kFaultKindCount; ++k) {
    if (active_per_kind_[k] > 0) mask |= 1u << k;
  }
  return mask;
}

}  // namespace zenith::plant
