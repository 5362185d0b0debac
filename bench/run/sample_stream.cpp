#include "bench/run/sample_stream.hpp"

namespace zenith::bench {

RecordStreams::RecordStreams(std::int64_t every_ns, std::int64_t t0_ns, std::int64_t end_ns,
                             std::int64_t truth_period_ns)
    : t0_ns_(t0_ns), telemetry_(every_ns, t0_ns, end_ns), truth_(every_ns, t0_ns, end_ns) {
  truth_gaps_.period_ns = truth_period_ns;
}

void RecordStreams::add_telemetry(const std::vector<zenith_acu_AcuTelemetry>& read,
                                  std::vector<zenith_acu_AcuTelemetry>& kept) {
  for (const auto& s : read) {
    if (!telemetry_.wanted(s)) continue;
    telemetry_.add(s, telemetry_seq_.add(s.seq), kept);
    const bool fault = s.state == zenith_acu_kStateFault;
    const std::int64_t t = s.t_ns - t0_ns_;
    if (fault && !in_fault_) fault_spans_ns_.emplace_back(t, t);
    if (fault) fault_spans_ns_.back().second = t;
    in_fault_ = fault;
  }
}

void RecordStreams::add_truth(const std::vector<zenith_plant_PlantTruth>& read,
                              std::vector<zenith_plant_PlantTruth>& kept) {
  for (const auto& s : read) {
    if (!truth_.wanted(s)) continue;
    truth_gaps_.add(s.t_ns - t0_ns_);
    truth_.add(s, false, kept);
  }
}

void RecordStreams::flush(std::vector<zenith_acu_AcuTelemetry>& telemetry,
                          std::vector<zenith_plant_PlantTruth>& truth) {
  telemetry_.flush(telemetry);
  truth_.flush(truth);
}

StreamCounts RecordStreams::counts() const {
  StreamCounts c;
  c.telemetry_lost = telemetry_seq_.lost;
  c.telemetry_last_ns = telemetry_.last_ns() < 0 ? -1 : telemetry_.last_ns() - t0_ns_;
  c.truth = truth_gaps_;
  c.fault_spans_ns = fault_spans_ns_;
  return c;
}

}  // namespace zenith::bench
