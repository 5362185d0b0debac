#include "controller/acu/acu_dds.hpp"

namespace zenith::ctl {

void LoopSnapshot::store(AcuPhase p, std::int64_t t_ns, const Vec3& b,
                         std::uint32_t fault_mask) noexcept {
  for (int i = 0; i < 3; ++i) boresight[i].store(b[i], std::memory_order_relaxed);
  faults.store(fault_mask, std::memory_order_relaxed);
  sync_ns.store(t_ns, std::memory_order_relaxed);
  phase.store(static_cast<std::uint8_t>(p), std::memory_order_release);
}

CommandContext LoopSnapshot::load(const ControlConfig& control) const noexcept {
  CommandContext c;
  c.control = &control;
  c.phase = static_cast<AcuPhase>(phase.load(std::memory_order_acquire));
  c.now_ns = sync_ns.load(std::memory_order_relaxed);
  c.faults = faults.load(std::memory_order_relaxed);
  c.receiver_expected = receiver_expected.load(std::memory_order_relaxed);
  Vec3 b(boresight[0].load(std::memory_order_relaxed), boresight[1].load(std::memory_order_relaxed),
         boresight[2].load(std::memory_order_relaxed));
  c.current_boresight = b.norm() > 0.5 ? Vec3(b.normalized()) : Vec3(Vec3::UnitZ());
  return c;
}

AcuDds::AcuDds(dds_domainid_t domain, const ControlConfig& control, AcuCommandRing& commands,
               const LoopSnapshot& snapshot, std::size_t telemetry_ring_samples,
               std::size_t telemetry_batch)
    : control_(control),
      commands_(commands),
      snapshot_(snapshot),
      participant_(domain),
      telemetry_writer_(dds::contract::make_writer(participant_, dds::contract::kAcuTelemetry)),
      status_writer_(dds::contract::make_writer(participant_, dds::contract::kAcuStatus)),
      ack_writer_(dds::contract::make_writer(participant_, dds::contract::kAcuAck)),
      command_reader_(dds::contract::make_reader(participant_, dds::contract::kAcuCommand)),
      stop_guard_(dds::check(dds_create_guardcondition(DDS_CYCLONEDDS_HANDLE),
                             "the ACU's DDS stop guard condition")),
      telemetry_(std::make_unique<dds::AsyncWriter<AcuTelemetrySample>>(
          telemetry_writer_.get(), telemetry_ring_samples, dds::DrainMode::kThread,
          telemetry_batch)),
      status_(std::make_unique<dds::AsyncWriter<AcuStatusSample>>(status_writer_.get(), 256)),
      acks_(std::make_unique<dds::AsyncWriter<AcuAckSample>>(ack_writer_.get(), 256)) {
  thread_ = std::thread([this] { command_thread(); });
}

AcuDds::~AcuDds() {
  stop_.store(true);
  dds_set_guardcondition(stop_guard_.get(), true);
  if (thread_.joinable()) thread_.join();
  telemetry_.reset();
  status_.reset();
  acks_.reset();
}

bool AcuDds::publish_telemetry(AcuTelemetrySample& sample) noexcept {
  release_held_acks();  // every cycle
  sample.seq = telemetry_seq_;
  if (!telemetry_->publish(sample)) return false;
  ++telemetry_seq_;
  return true;
}

bool AcuDds::publish_status(AcuStatusSample& sample) noexcept {
  sample.seq = status_seq_;
  if (!status_->publish(sample)) return false;
  ++status_seq_;
  return true;
}

AcuAckSample AcuDds::make_ack(std::uint64_t command_seq, std::uint8_t kind, std::uint8_t result,
                              std::int64_t t_ns, std::string_view reason) noexcept {
  AcuAckSample a{};
  a.seq = ack_seq_.fetch_add(1);
  a.command_seq = command_seq;
  a.kind = kind;
  a.result = result;
  a.t_ns = t_ns;
  dds::copy_bounded(a.reason, reason);
  return a;
}

bool AcuDds::publish_ack(std::uint64_t arrival, std::uint64_t command_seq, std::uint8_t kind,
                         std::uint8_t result, std::int64_t t_ns, const char* reason) noexcept {
  release_held_acks();
  if (arrival > accepted_through_.load(std::memory_order_acquire) && held_count_ < kHeldMax) {
    held_[held_count_++] = {arrival, command_seq, kind, result, t_ns, reason};
    return true;
  }
  return acks_->publish(make_ack(command_seq, kind, result, t_ns, reason));
}

void AcuDds::release_held_acks() noexcept {
  if (held_count_ == 0) return;
  const std::uint64_t through = accepted_through_.load(std::memory_order_acquire);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < held_count_; ++i) {
    const HeldAck& h = held_[i];
    if (h.arrival <= through) {
      acks_->publish(make_ack(h.command_seq, h.kind, h.result, h.t_ns, h.reason));
    } else {
      held_[kept++] = h;
    }
  }
  held_count_ = kept;
}

void AcuDds::ack_now(std::uint64_t command_seq, std::uint8_t kind, std::uint8_t result,
                     std::int64_t t_ns, std::string_view reason) noexcept {
  const AcuAckSample a = make_ack(command_seq, kind, result, t_ns, reason);
  // The command thread may block here (a slow reader); the loop's acks go through its ring.
  (void)dds_write(ack_writer_.get(), &a);
  dds_write_flush(ack_writer_.get());
}

void AcuDds::handle(const AcuCommandSample& sample) {
  received_.fetch_add(1);
  const CommandContext ctx = snapshot_.load(control_);
  DecodedCommand d = decode_command(sample, ctx);
  if (!d.ok) {
    rejected_.fetch_add(1);
    ack_now(sample.seq, sample.kind, zenith_acu_kAckRejected, ctx.now_ns, d.reason);
    return;
  }
  // Hand over, then acknowledge: a sender holding virtual time lets it run once "accepted"
  // arrives, and the loop must have the command by then, or it may apply it a cycle late (or
  // later, when this thread is descheduled in between). The loop holds the command's
  // "applied" back until this "accepted" is out (publish_ack), so the order stays.
  // The acceptance carries what validation left out of a program track (rows out of reach).
  const std::string note = d.command.prepared.result.note;
  const std::uint64_t arrival = ++arrivals_;
  d.command.arrival = arrival;
  const bool handed_over = commands_.push(std::move(d.command));
  ack_now(sample.seq, sample.kind, zenith_acu_kAckAccepted, ctx.now_ns, note);
  accepted_through_.store(arrival, std::memory_order_release);
  if (!handed_over) {
    ring_full_.fetch_add(1);
    ack_now(sample.seq, sample.kind, zenith_acu_kAckRefused, ctx.now_ns,
            "queue: too many commands waiting for their time");
  }
}

void AcuDds::command_thread() noexcept {
  dds::Entity waitset(dds_create_waitset(DDS_CYCLONEDDS_HANDLE));
  dds::Entity cond(dds_create_readcondition(command_reader_.get(), DDS_ANY_STATE));
  dds_waitset_attach(waitset.get(), cond.get(), 0);
  dds_waitset_attach(waitset.get(), stop_guard_.get(), 0);
  while (!stop_.load()) {
    if (dds_waitset_wait(waitset.get(), nullptr, 0, DDS_MSECS(100)) <= 0) continue;
    for (;;) {
      void* samples[16] = {};
      dds_sample_info_t infos[16];
      const dds_return_t n = dds_take(command_reader_.get(), samples, infos, 16, 16);
      if (n <= 0) break;
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        try {
          handle(*static_cast<const AcuCommandSample*>(samples[i]));
        } catch (const std::exception& e) {
          const auto* s = static_cast<const AcuCommandSample*>(samples[i]);
          rejected_.fetch_add(1);
          ack_now(s->seq, s->kind, zenith_acu_kAckRejected, 0, e.what());
        }
      }
      dds_return_loan(command_reader_.get(), samples, n);
    }
  }
}

bool AcuDds::wait_for_readers(int count, std::chrono::milliseconds timeout, dds::StopCheck stop) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (const dds_entity_t w : {telemetry_writer_.get(), status_writer_.get(), ack_writer_.get()}) {
    if (!dds::wait_for_matches(w, count, dds::time_left(deadline), stop)) return false;
  }
  return true;
}

bool AcuDds::flush(std::chrono::milliseconds timeout) {
  const bool a = acks_->flush(timeout);
  const bool s = status_->flush(timeout);
  return telemetry_->flush(timeout) && a && s;
}

bool AcuDds::finish(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const bool a = acks_->finish(timeout);
  const bool s = status_->finish(dds::time_left(deadline));
  return telemetry_->finish(dds::time_left(deadline)) && a && s;
}

AcuDdsStats AcuDds::stats() const noexcept {
  return {telemetry_->stats(), status_->stats(), acks_->stats(),
          received_.load(),    rejected_.load(), ring_full_.load()};
}

}  // namespace zenith::ctl
