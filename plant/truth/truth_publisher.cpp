#include "plant/truth/truth_publisher.hpp"

namespace zenith::plant {

TruthPublisher::TruthPublisher(dds_domainid_t domain, std::size_t ring_samples, std::size_t batch)
    : participant_(domain),
      truth_writer_(dds::contract::make_writer(participant_, dds::contract::kPlantTruth)),
      event_writer_(dds::contract::make_writer(participant_, dds::contract::kPlantEvent)),
      commands_(dds::contract::make_typed_reader(participant_, dds::contract::kPlantFaultCommand)),
      truth_(std::make_unique<dds::AsyncWriter<TruthSample>>(truth_writer_.get(), ring_samples,
                                                             dds::DrainMode::kThread, batch)),
      events_(std::make_unique<dds::AsyncWriter<TruthEvent>>(event_writer_.get(), 1024)) {}

TruthPublisher::~TruthPublisher() {
  // The writers' threads drain before the DDS writers go.
  truth_.reset();
  events_.reset();
}

bool TruthPublisher::publish(TruthSample& truth) noexcept {
  truth.seq = truth_seq_;
  truth.events_published = event_seq_;
  if (!truth_->publish(truth)) return false;
  ++truth_seq_;
  return true;
}

bool TruthPublisher::event(std::int64_t t_ns, std::string_view kind, std::string_view target,
                           std::string_view fault, std::string_view detail, double value) noexcept {
  TruthEvent e{};
  e.seq = event_seq_;
  e.t_ns = t_ns;
  copy_bounded(e.kind, kind);
  copy_bounded(e.target, target);
  copy_bounded(e.fault, fault);
  copy_bounded(e.detail, detail);
  e.value = value;
  if (!events_->publish(e)) return false;
  ++event_seq_;
  return true;
}

std::vector<FaultCommandSample> TruthPublisher::take_fault_commands() {
  std::vector<FaultCommandSample> out;
  commands_.take(out);
  return out;
}

bool TruthPublisher::wait_for_readers(int count, std::chrono::milliseconds timeout,
                                      dds::StopCheck stop) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!dds::wait_for_matches(truth_writer_.get(), count, timeout, stop)) return false;
  return dds::wait_for_matches(event_writer_.get(), count, dds::time_left(deadline), stop);
}

bool TruthPublisher::flush(std::chrono::milliseconds timeout) {
  const bool events_ok = events_->flush(timeout);
  return truth_->flush(timeout) && events_ok;
}

bool TruthPublisher::finish(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const bool events_ok = events_->finish(timeout);
  return truth_->finish(dds::time_left(deadline)) && events_ok;
}

TruthPublisherStats TruthPublisher::stats() const noexcept {
  return {truth_->stats(), events_->stats()};
}

}  // namespace zenith::plant
